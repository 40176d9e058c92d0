#include "model.hpp"

#include <cmath>
#include <fstream>

namespace graspflow::recognition {

std::size_t ViewModel::feature_count() const {
  std::size_t n = 0;
  for (const auto& v : views) n += v.features.size();
  return n;
}

namespace {

// Features as one N x 9 matrix (x, y, size, angle, offset_x, offset_y, depth, root, source): compact in
// the file and cheap to parse, unlike a map per feature.
constexpr int kFeatureColumns = 9;

cv::Mat features_to_mat(const std::vector<ModelFeature>& fs) {
  cv::Mat m(static_cast<int>(fs.size()), kFeatureColumns, CV_32F);
  for (int i = 0; i < m.rows; ++i) {
    const auto& f = fs[static_cast<std::size_t>(i)];
    const float row[kFeatureColumns] = {f.pt.x, f.pt.y, f.size, f.angle, f.offset.x, f.offset.y, f.depth,
                                        static_cast<float>(f.root), static_cast<float>(f.source)};
    std::copy(row, row + kFeatureColumns, m.ptr<float>(i));
  }
  return m;
}

std::vector<ModelFeature> features_from_mat(const cv::Mat& m) {
  std::vector<ModelFeature> fs(static_cast<std::size_t>(m.rows));
  for (int i = 0; i < m.rows; ++i) {
    const float* r = m.ptr<float>(i);
    auto& f = fs[static_cast<std::size_t>(i)];
    f.pt = {r[0], r[1]};
    f.size = r[2];
    f.angle = r[3];
    f.offset = {r[4], r[5]};
    f.depth = r[6];
    f.root = static_cast<int>(r[7]);
    f.source = static_cast<int>(r[8]);
  }
  return fs;
}

}  // namespace

void save_model(const ViewModel& model, const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw ModelError("cannot write model file '" + path + "'");
    fs << "format" << ViewModel::kFormat << "version" << ViewModel::kVersion;
    fs << "name" << model.name;
    fs << "object_size" << std::vector<double>{model.object_size.x(), model.object_size.y(), model.object_size.z()};
    fs << "training_max_dimension" << model.training_max_dimension;
    fs << "threshold_fraction" << model.threshold_fraction;
    fs << "views" << "[";
    for (const auto& v : model.views) {
      fs << "{";
      fs << "id" << v.id << "centre" << v.centre << "extent" << cv::Vec4f(v.extent.x, v.extent.y, v.extent.width, v.extent.height);
      fs << "links" << v.links << "images" << v.images << "outline" << v.outline;
      fs << "features" << features_to_mat(v.features) << "descriptors" << v.descriptors;
      fs << "}";
    }
    fs << "]";
    fs.release();
  } catch (const cv::Exception& e) {
    throw ModelError("cannot write model file '" + path + "': " + e.msg);
  }
}

ViewModel load_model(const std::string& path) {
  if (!std::ifstream(path).good()) throw ModelError("model file '" + path + "' does not exist or cannot be read");
  const std::string where = "model file '" + path + "': ";
  ViewModel model;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw ModelError(where + "not a readable YAML/XML/JSON file");
    std::string format;
    fs["format"] >> format;
    if (format != ViewModel::kFormat)
      throw ModelError(where + "not a view model (format '" + format + "', expected '" + ViewModel::kFormat + "')");
    if (fs["version"].empty() || !fs["version"].isInt()) throw ModelError(where + "has no integer 'version'");
    const int version = static_cast<int>(fs["version"]);
    if (version != ViewModel::kVersion)
      throw ModelError(where + "has version " + std::to_string(version) + ", this build reads version " +
                       std::to_string(ViewModel::kVersion) + " (retrain it with graspflow train-views)");
    fs["name"] >> model.name;
    std::vector<double> size;
    fs["object_size"] >> size;
    if (size.size() != 3) throw ModelError(where + "'object_size' must have 3 values");
    model.object_size = Eigen::Vector3d(size[0], size[1], size[2]);
    fs["training_max_dimension"] >> model.training_max_dimension;
    fs["threshold_fraction"] >> model.threshold_fraction;
    if (!(model.training_max_dimension > 0)) throw ModelError(where + "'training_max_dimension' must be > 0");
    const cv::FileNode views = fs["views"];
    if (!views.isSeq()) throw ModelError(where + "'views' must be a list");
    for (const auto& vn : views) {
      ModelView v;
      vn["id"] >> v.id;
      vn["centre"] >> v.centre;
      cv::Vec4f e;
      vn["extent"] >> e;
      v.extent = cv::Rect2f(e[0], e[1], e[2], e[3]);
      vn["links"] >> v.links;
      vn["images"] >> v.images;
      vn["outline"] >> v.outline;
      cv::Mat feats;
      vn["features"] >> feats;
      vn["descriptors"] >> v.descriptors;
      const std::string which = where + "view " + std::to_string(v.id) + ": ";
      if (feats.empty() || feats.cols != kFeatureColumns || feats.type() != CV_32F)
        throw ModelError(which + "'features' must be a non-empty N x " + std::to_string(kFeatureColumns) +
                         " float matrix");
      if (v.descriptors.rows != feats.rows || v.descriptors.type() != CV_32F)
        throw ModelError(which + "'descriptors' must be a float matrix with one row per feature");
      if (!(v.extent.width > 0 && v.extent.height > 0)) throw ModelError(which + "'extent' must be a positive box");
      if (v.outline.size() < 3) throw ModelError(which + "'outline' needs at least 3 points");
      v.features = features_from_mat(feats);
      for (const auto& f : v.features) {
        if (!std::isfinite(f.pt.x) || !std::isfinite(f.pt.y) || !(f.size > 0) || !std::isfinite(f.angle))
          throw ModelError(which + "a feature has a non-finite location, scale or angle");
        if (f.root < -1 || f.root >= static_cast<int>(v.features.size()))
          throw ModelError(which + "a feature links to a feature that does not exist");
        if (f.source < 0 || f.source >= static_cast<int>(std::max<std::size_t>(1, v.images.size())))
          throw ModelError(which + "a feature names a training image the view does not list");
      }
      model.views.push_back(std::move(v));
    }
    if (model.views.empty()) throw ModelError(where + "has no views");
  } catch (const cv::Exception& e) {
    throw ModelError(where + "cannot be parsed (corrupt?): " + e.msg);
  }
  return model;
}

}  // namespace graspflow::recognition
