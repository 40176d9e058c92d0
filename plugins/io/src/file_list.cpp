#include "file_list.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace graspflow::io {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_glob_chars(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      // Compare the runs as numbers without converting (runs may be longer than int64).
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;  // equal in natural order (frame01 vs frame1): any fixed order
}

std::vector<std::string> expand_pattern(const std::string& pattern, const std::vector<std::string>& extensions) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!has_glob_chars(pattern) && fs::is_directory(pattern, ec)) {
    for (const auto& e : fs::directory_iterator(pattern, ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.' || !e.is_regular_file(ec)) continue;
      const std::string ext = lower(e.path().extension().string());
      if (std::any_of(extensions.begin(), extensions.end(), [&](const std::string& x) {
            return ext == "." + lower(x);
          }))
        out.push_back(e.path().string());
    }
  } else if (has_glob_chars(pattern)) {
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
      for (std::size_t k = 0; k < g.gl_pathc; ++k)
        if (fs::is_regular_file(g.gl_pathv[k], ec)) out.emplace_back(g.gl_pathv[k]);
    ::globfree(&g);
  } else {
    if (!fs::is_regular_file(pattern, ec)) throw std::runtime_error("'" + pattern + "': no such file or folder");
    out.push_back(pattern);
  }
  std::sort(out.begin(), out.end(), natural_less);
  return out;
}

std::vector<std::string> collect_files(const NodeContext& ctx, const std::string& path,
                                       const std::vector<std::string>& files,
                                       const std::vector<std::string>& extensions, std::string& described) {
  if (!path.empty() && !files.empty()) throw std::runtime_error("set either a path or a files list, not both");
  std::vector<std::string> out;
  if (!files.empty()) {
    described = "[" + join(files) + "]";
    std::error_code ec;
    for (const auto& f : files) {
      const std::string p = ctx.resolve_path(f);
      if (!fs::is_regular_file(p, ec)) throw std::runtime_error("listed file '" + p + "' does not exist");
      out.push_back(p);
    }
    return out;
  }
  if (path.empty()) throw std::runtime_error("no files: set a path (folder, glob pattern or file) or a files list");
  const std::string p = ctx.resolve_path(path);
  described = "'" + p + "'";
  out = expand_pattern(p, extensions);
  if (out.empty()) {
    std::error_code ec;
    throw std::runtime_error("no files match " + described +
                             (fs::is_directory(p, ec) ? " (folder without files ending in " + join(extensions) + ")"
                                                      : ""));
  }
  return out;
}

std::optional<std::int64_t> number_in_name(const std::string& text, const std::regex& re, const std::string& unit) {
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::nullopt;
  const std::string s = m.size() > 1 && m[1].matched ? m[1].str() : m[0].str();
  const std::int64_t scale = unit == "s" ? 1000000000 : unit == "ms" ? 1000000 : unit == "us" ? 1000 : 1;
  // Integer and fraction parsed separately: a double would lose nanoseconds of epoch seconds.
  const auto dot = s.find('.');
  const std::string whole = s.substr(0, dot), frac = dot == std::string::npos ? "" : s.substr(dot + 1);
  if (whole.empty() && frac.empty()) return std::nullopt;
  std::int64_t value = 0;
  for (char c : whole) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    if (value > (INT64_MAX / 10 - 9) / scale) return std::nullopt;  // would overflow in ns
    value = value * 10 + (c - '0');
  }
  value *= scale;
  std::int64_t place = scale;
  for (char c : frac) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    place /= 10;
    value += (c - '0') * place;
    if (place == 0) break;
  }
  return value;
}

void declare_file_list_params(Contract& c, const std::string& what, const std::vector<std::string>& extensions) {
  c.param<std::string>("path", "",
                       "a folder (its " + what + " files, by extension), a glob pattern (rec/*." +
                           (extensions.empty() ? std::string("png") : extensions.front()) + ") or one file; "
                       "relative to the graph file. Sorted naturally (frame2 before frame10)");
  c.param<std::vector<std::string>>("files", {}, "the " + what + " files in this order (instead of path)");
  c.param<std::vector<std::string>>("extensions", extensions, "file extensions taken from a folder");
  c.param<bool>("loop", false, "start again after the last file (timestamps keep increasing)");
  c.param<double>("fps", 30.0, "frame rate of the fps timestamps (frame i at i / fps)").range(1e-6, 1e6);
  c.param<std::string>("timestamps", "fps",
                       "fps: frame index / fps; name: the number number_regex finds in the file name")
      .one_of({"fps", "name"});
  c.param<std::string>("number_regex", "([0-9]+(?:\\.[0-9]+)?)[^0-9]*$",
                       "ECMAScript regex searched in the file name without its extension; its first group (else "
                       "the match) is the file's number: its timestamp, and the key that pairs files by number. "
                       "Default: the last number in the name")
      .check<std::string>(
          [](const std::string& s) {
            try {
              std::regex r(s);
              return true;
            } catch (const std::regex_error&) {
              return false;
            }
          },
          "must be a valid ECMAScript regular expression");
  c.param<std::string>("timestamp_unit", "ns", "unit of the number in the name (timestamps: name)")
      .one_of({"ns", "us", "ms", "s"});
  c.param<std::string>("on_bad_file", "error", "a file that cannot be read: error (stop the run) or skip it (warning)")
      .one_of({"error", "skip"});
}

FileList FileList::from_params(const NodeContext& ctx) {
  const auto& p = ctx.params();
  FileList l;
  l.files_ = collect_files(ctx, p.get<std::string>("path"), p.get<std::vector<std::string>>("files"),
                           p.get<std::vector<std::string>>("extensions"), l.pattern_);
  l.number_re_ = std::regex(p.get<std::string>("number_regex"));
  l.unit_ = p.get<std::string>("timestamp_unit");
  l.fps_ = p.get<double>("fps");
  l.loop_ = p.get<bool>("loop");
  l.skip_bad_ = p.get<std::string>("on_bad_file") == "skip";
  if (p.get<std::string>("timestamps") == "name") {
    for (const auto& f : l.files_) {
      const auto ts = number_in_name(fs::path(f).stem().string(), l.number_re_, l.unit_);
      if (!ts)
        throw std::runtime_error("file '" + f + "': number_regex '" + p.get<std::string>("number_regex") +
                                 "' finds no timestamp in its name");
      if (!l.name_ts_.empty() && *ts <= l.name_ts_.back())
        throw std::runtime_error("file '" + f + "': its timestamp " + std::to_string(*ts) +
                                 " ns is not after the one of '" + l.files_[l.name_ts_.size() - 1] + "' (" +
                                 std::to_string(l.name_ts_.back()) + " ns); timestamps must increase in file order");
      l.name_ts_.push_back(*ts);
    }
  }
  return l;
}

std::optional<FileItem> FileList::next() {
  if (pos_ == files_.size()) {
    if (!loop_) return std::nullopt;
    pos_ = 0;
    ++pass_;
  }
  FileItem item;
  item.index = pos_;
  item.path = files_[pos_];
  const double period_ns = 1e9 / fps_;
  if (name_ts_.empty()) {
    item.timestamp = static_cast<Timestamp>(static_cast<double>(pass_ * files_.size() + pos_) * period_ns);
  } else {
    // A loop continues one mean gap (one fps period for a single file) after the last file.
    const Timestamp span = name_ts_.back() - name_ts_.front();
    const Timestamp gap = files_.size() > 1 ? span / static_cast<Timestamp>(files_.size() - 1)
                                            : static_cast<Timestamp>(period_ns);
    item.timestamp = name_ts_[pos_] + static_cast<Timestamp>(pass_) * (span + std::max<Timestamp>(gap, 1));
  }
  ++pos_;
  return item;
}

void FileList::bad_file_skipped(const std::string& path) {
  if (++bad_in_a_row_ >= files_.size())
    throw std::runtime_error("every file of " + pattern_ + " is unreadable (the last: '" + path + "')");
}

std::vector<std::string> FileList::pair(const std::vector<std::string>& others, const std::string& rule,
                                        const std::vector<std::string>& replace,
                                        const std::string& others_pattern) const {
  std::vector<std::string> out;
  if (rule == "order") {
    if (others.size() != files_.size())
      throw std::runtime_error(std::to_string(files_.size()) + " files in " + pattern_ + " but " +
                               std::to_string(others.size()) + " in " + others_pattern +
                               " (pair_by: order needs as many)");
    return others;
  }
  for (const auto& f : files_) {
    const std::string stem = fs::path(f).stem().string();
    std::string found, wanted;
    if (rule == "number") {
      const auto n = number_in_name(stem, number_re_, "ns");
      if (!n) throw std::runtime_error("file '" + f + "': number_regex finds no number to pair it by");
      wanted = "a file numbered " + std::to_string(*n);
      for (const auto& o : others)
        if (number_in_name(fs::path(o).stem().string(), number_re_, "ns") == n) {
          found = o;
          break;
        }
    } else {
      std::string key = stem;
      if (replace.size() == 2 && !replace[0].empty()) {
        const auto at = key.find(replace[0]);
        if (at != std::string::npos) key.replace(at, replace[0].size(), replace[1]);
      }
      wanted = "a file named '" + key + ".*'";
      for (const auto& o : others)
        if (fs::path(o).stem().string() == key) {
          found = o;
          break;
        }
    }
    if (found.empty())
      throw std::runtime_error("file '" + f + "' has no partner in " + others_pattern + " (looked for " + wanted + ")");
    out.push_back(found);
  }
  return out;
}

}  // namespace graspflow::io
