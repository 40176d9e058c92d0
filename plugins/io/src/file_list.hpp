// The file list shared by every file source (image_files, depth_files, pcd_source): which files a
// `path` (folder, glob pattern or one file) or a `files` list names, their order, the timestamp of
// each, looping, and pairing a second list (depth) with the first. One implementation, so that
// every source orders, stamps and reports missing files the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "graspflow/contract.hpp"
#include "graspflow/node.hpp"
#include "io_files.hpp"

namespace graspflow::io {

// Natural order: digit runs compare as numbers, so frame2 sorts before frame10.
bool natural_less(const std::string& a, const std::string& b);

// Files named by `pattern`: a folder (its regular, non-hidden files whose extension is in
// `extensions`, case-insensitive), a glob pattern (any file it matches) or one file; naturally
// sorted. Empty when nothing matches; std::runtime_error when a single file does not exist.
std::vector<std::string> expand_pattern(const std::string& pattern, const std::vector<std::string>& extensions);

// The files of a `path` parameter value and a `files` list (one of them set), each resolved
// against the graph file's folder; `described` gets the user's text for messages.
// std::runtime_error naming the pattern or file when nothing matches or a listed file is missing.
std::vector<std::string> collect_files(const NodeContext& ctx, const std::string& path,
                                       const std::vector<std::string>& files,
                                       const std::vector<std::string>& extensions, std::string& described);

// A decimal number in `text` captured by `re`'s first group (or its whole match), in nanoseconds
// for the unit ns, us, ms or s. "1690000000.25" in s -> 1690000000250000000, exactly.
std::optional<std::int64_t> number_in_name(const std::string& text, const std::regex& re, const std::string& unit);

// Declares path, files, extensions, loop, fps, timestamps, number_regex, timestamp_unit and
// on_bad_file. `what` names the files in the docs ("image", "depth image", "point cloud").
void declare_file_list_params(Contract& c, const std::string& what, const std::vector<std::string>& extensions);

struct FileItem {
  std::size_t index = 0;  // position in the list
  std::string path;
  Timestamp timestamp = 0;
};

class FileList {
 public:
  // From the parameters declared above. std::runtime_error naming the pattern when nothing
  // matches, a listed file is missing, or name timestamps are missing or do not increase.
  static FileList from_params(const NodeContext& ctx);

  const std::vector<std::string>& files() const { return files_; }
  const std::string& pattern() const { return pattern_; }  // what the user gave, for messages
  // The next file and its timestamp; nullopt when the list is done (never with loop).
  std::optional<FileItem> next();
  // The next file that `read(item)` reads without throwing BadFile; with on_bad_file: skip, a bad
  // file is logged and the one after it is tried, and a list of nothing but bad files ends with
  // an error instead of looping for ever.
  template <class Read>
  std::optional<FileItem> next_read(NodeContext& ctx, Read&& read) {
    for (;;) {
      auto item = next();
      if (!item) return item;
      try {
        read(*item);
      } catch (const BadFile& e) {
        if (!skip_bad_) throw;
        ctx.log(LogLevel::Warn, std::string("skipped: ") + e.what());
        bad_file_skipped(item->path);
        continue;
      }
      bad_in_a_row_ = 0;
      return item;
    }
  }

  // The file of `others` paired with files()[i] by `rule` (number, stem, order): number = the
  // same number_regex value in both names, stem = the same stem after replacing replace[0] with
  // replace[1] in the colour file's stem. std::runtime_error naming both sides when one is missing.
  std::vector<std::string> pair(const std::vector<std::string>& others, const std::string& rule,
                                const std::vector<std::string>& replace, const std::string& others_pattern) const;

 private:
  void bad_file_skipped(const std::string& path);
  std::vector<std::string> files_;
  std::vector<Timestamp> name_ts_;  // from the names; empty: timestamps from fps
  std::string pattern_;
  std::regex number_re_;
  std::string unit_;
  double fps_ = 30;
  bool loop_ = false, skip_bad_ = false;
  std::size_t pos_ = 0, pass_ = 0, bad_in_a_row_ = 0;
};

}  // namespace graspflow::io
