#include "packet_codec.hpp"

#include <cstring>
#include <limits>
#include <type_traits>

namespace graspflow::ros_bridge {

namespace {

// Only little-endian hosts write and read these bytes directly (x86, ARM as used by ROS).
static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559, "IEEE 754 doubles needed");

class Writer {
 public:
  explicit Writer(Bytes& out) : out_(out) { u32(kPacketFormat); }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void u32(std::uint32_t v) { pod(v); }
  void i32(std::int32_t v) { pod(v); }
  void f64(double v) { pod(v); }
  void f32(float v) { pod(v); }
  void u8(std::uint8_t v) { pod(v); }
  void count(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw CodecError("too many elements to encode");
    u32(static_cast<std::uint32_t>(n));
  }
  void str(const std::string& s) {
    count(s.size());
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void mat(const cv::Mat& m) {
    const cv::Mat c = m.isContinuous() ? m : m.clone();
    i32(c.rows);
    i32(c.cols);
    i32(c.type());
    const auto* p = c.ptr<std::uint8_t>();
    if (!c.empty()) out_.insert(out_.end(), p, p + c.total() * c.elemSize());
  }
  void iso(const Eigen::Isometry3d& T) {
    for (int i = 0; i < 16; ++i) f64(T.matrix().data()[i]);
  }
  void vec3(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) f64(v[i]);
  }
  void rect(const cv::Rect2d& r) {
    f64(r.x), f64(r.y), f64(r.width), f64(r.height);
  }
  void rrect(const cv::RotatedRect& r) {
    f32(r.center.x), f32(r.center.y), f32(r.size.width), f32(r.size.height), f32(r.angle);
  }
  void size(const cv::Size& s) { i32(s.width), i32(s.height); }
  void camera(const std::optional<CameraModel>& c) {
    u8(c ? 1 : 0);
    if (!c) return;
    i32(c->width), i32(c->height), f64(c->fx), f64(c->fy), f64(c->cx), f64(c->cy);
    count(c->distortion.size());
    for (double d : c->distortion) f64(d);
  }

 private:
  Bytes& out_;
};

class Reader {
 public:
  explicit Reader(const Bytes& in) : in_(in) {
    const std::uint32_t version = u32();
    if (version != kPacketFormat)
      throw CodecError("packet format " + std::to_string(version) + ", this build reads " + std::to_string(kPacketFormat));
  }
  template <class T>
  T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::uint32_t u32() { return pod<std::uint32_t>(); }
  std::int32_t i32() { return pod<std::int32_t>(); }
  double f64() { return pod<double>(); }
  float f32() { return pod<float>(); }
  std::uint8_t u8() { return pod<std::uint8_t>(); }
  // A count of elements that take at least `min_bytes` each: checked against what is left, so
  // a corrupt count cannot make the reader allocate gigabytes.
  std::size_t count(std::size_t min_bytes) {
    const std::size_t n = u32();
    if (min_bytes > 0 && n > (in_.size() - at_) / min_bytes) throw CodecError("element count " + std::to_string(n) + " exceeds the data");
    return n;
  }
  std::string str() {
    const std::size_t n = count(1);
    std::string s(reinterpret_cast<const char*>(in_.data() + at_), n);
    at_ += n;
    return s;
  }
  cv::Mat mat() {
    const int rows = i32(), cols = i32(), type = i32();
    if (rows < 0 || cols < 0 || type < 0 || CV_MAT_CN(type) > 4 || type >= CV_MAKETYPE(0, CV_CN_MAX)) throw CodecError("malformed matrix header");
    if (rows == 0 || cols == 0) return cv::Mat();
    const std::size_t elem = CV_ELEM_SIZE(type);
    const std::size_t bytes = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) * elem;
    need(bytes);
    cv::Mat m(rows, cols, type);
    std::memcpy(m.data, in_.data() + at_, bytes);
    at_ += bytes;
    return m;
  }
  Eigen::Isometry3d iso() {
    Eigen::Isometry3d T;
    for (int i = 0; i < 16; ++i) T.matrix().data()[i] = f64();
    return T;
  }
  Eigen::Vector3d vec3() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = f64();
    return v;
  }
  cv::Rect2d rect() {
    cv::Rect2d r;
    r.x = f64(), r.y = f64(), r.width = f64(), r.height = f64();
    return r;
  }
  cv::RotatedRect rrect() {
    cv::RotatedRect r;
    r.center.x = f32(), r.center.y = f32(), r.size.width = f32(), r.size.height = f32(), r.angle = f32();
    return r;
  }
  cv::Size size() {
    cv::Size s;
    s.width = i32(), s.height = i32();
    return s;
  }
  std::optional<CameraModel> camera() {
    if (!u8()) return std::nullopt;
    CameraModel c;
    c.width = i32(), c.height = i32(), c.fx = f64(), c.fy = f64(), c.cx = f64(), c.cy = f64();
    c.distortion.resize(count(8));
    for (double& d : c.distortion) d = f64();
    return c;
  }
  void end() const {
    if (at_ != in_.size()) throw CodecError(std::to_string(in_.size() - at_) + " bytes left over after the value");
  }

 private:
  void need(std::size_t n) const {
    if (n > in_.size() - at_) throw CodecError("data ends early (" + std::to_string(in_.size()) + " bytes)");
  }
  const Bytes& in_;
  std::size_t at_ = 0;
};

template <class F>
Bytes write(F&& body) {
  Bytes out;
  Writer w(out);
  body(w);
  return out;
}

template <class T, class F>
T read(const Bytes& bytes, F&& body) {
  Reader r(bytes);
  T v = body(r);
  r.end();
  return v;
}

}  // namespace

Bytes encode(const ObjectPoses& v) {
  return write([&](Writer& w) {
    w.str(v.frame_id);
    w.count(v.objects.size());
    for (const auto& o : v.objects) {
      w.str(o.id), w.iso(o.pose), w.vec3(o.size), w.f64(o.confidence), w.u8(o.metric ? 1 : 0);
      w.f64(o.pixel.x), w.f64(o.pixel.y), w.f64(o.scale), w.f64(o.angle_deg), w.rect(o.box), w.i32(o.inliers);
      w.count(o.votes.size());
      for (const auto& vote : o.votes)
        w.f64(vote.centre.x), w.f64(vote.centre.y), w.f64(vote.relative_depth), w.f64(vote.feature.x), w.f64(vote.feature.y);
    }
  });
}
template <>
ObjectPoses decode<ObjectPoses>(const Bytes& b) {
  return read<ObjectPoses>(b, [](Reader& r) {
    ObjectPoses v;
    v.frame_id = r.str();
    v.objects.resize(r.count(200));
    for (auto& o : v.objects) {
      o.id = r.str(), o.pose = r.iso(), o.size = r.vec3(), o.confidence = r.f64(), o.metric = r.u8() != 0;
      o.pixel.x = r.f64(), o.pixel.y = r.f64(), o.scale = r.f64(), o.angle_deg = r.f64(), o.box = r.rect(), o.inliers = r.i32();
      o.votes.resize(r.count(40));
      for (auto& vote : o.votes)
        vote.centre.x = r.f64(), vote.centre.y = r.f64(), vote.relative_depth = r.f64(), vote.feature.x = r.f64(),
        vote.feature.y = r.f64();
    }
    return v;
  });
}

Bytes encode(const GraspTargets& v) {
  return write([&](Writer& w) {
    w.str(v.frame_id);
    w.count(v.targets.size());
    for (const auto& t : v.targets) w.str(t.object_id), w.iso(t.pose), w.vec3(t.approach), w.f64(t.width), w.f64(t.score);
  });
}
template <>
GraspTargets decode<GraspTargets>(const Bytes& b) {
  return read<GraspTargets>(b, [](Reader& r) {
    GraspTargets v;
    v.frame_id = r.str();
    v.targets.resize(r.count(172));
    for (auto& t : v.targets) t.object_id = r.str(), t.pose = r.iso(), t.approach = r.vec3(), t.width = r.f64(), t.score = r.f64();
    return v;
  });
}

Bytes encode(const GroundTruth& v) {
  return write([&](Writer& w) {
    w.str(v.sensor_frame), w.str(v.world_frame), w.iso(v.world_T_sensor);
    w.count(v.objects.size());
    for (const auto& o : v.objects) {
      w.str(o.id), w.iso(o.pose_world), w.iso(o.pose_sensor), w.vec3(o.size), w.rect(o.box), w.rrect(o.obb);
      w.f64(o.angle_deg), w.f64(o.visible_fraction), w.mat(o.mask);
    }
  });
}
template <>
GroundTruth decode<GroundTruth>(const Bytes& b) {
  return read<GroundTruth>(b, [](Reader& r) {
    GroundTruth v;
    v.sensor_frame = r.str(), v.world_frame = r.str(), v.world_T_sensor = r.iso();
    v.objects.resize(r.count(300));
    for (auto& o : v.objects) {
      o.id = r.str(), o.pose_world = r.iso(), o.pose_sensor = r.iso(), o.size = r.vec3(), o.box = r.rect(), o.obb = r.rrect();
      o.angle_deg = r.f64(), o.visible_fraction = r.f64(), o.mask = r.mat();
    }
    return v;
  });
}

Bytes encode(const Detections& v) {
  return write([&](Writer& w) {
    w.str(v.frame_id), w.size(v.image_size);
    w.count(v.items.size());
    for (const auto& d : v.items) w.i32(d.class_id), w.str(d.label), w.f64(d.score), w.rect(d.box), w.rrect(d.rotated), w.mat(d.mask);
  });
}
template <>
Detections decode<Detections>(const Bytes& b) {
  return read<Detections>(b, [](Reader& r) {
    Detections v;
    v.frame_id = r.str(), v.image_size = r.size();
    v.items.resize(r.count(80));
    for (auto& d : v.items) d.class_id = r.i32(), d.label = r.str(), d.score = r.f64(), d.box = r.rect(), d.rotated = r.rrect(), d.mask = r.mat();
    return v;
  });
}

Bytes encode(const ArmState& v) {
  return write([&](Writer& w) {
    w.count(v.q.size());
    for (double q : v.q) w.f64(q);
    w.count(v.qd.size());
    for (double q : v.qd) w.f64(q);
    w.iso(v.tcp), w.f64(v.gripper_width), w.u8(v.moving ? 1 : 0), w.u8(v.holding ? 1 : 0), w.str(v.frame_id);
  });
}
template <>
ArmState decode<ArmState>(const Bytes& b) {
  return read<ArmState>(b, [](Reader& r) {
    ArmState v;
    v.q.resize(r.count(8));
    for (double& q : v.q) q = r.f64();
    v.qd.resize(r.count(8));
    for (double& q : v.qd) q = r.f64();
    v.tcp = r.iso(), v.gripper_width = r.f64(), v.moving = r.u8() != 0, v.holding = r.u8() != 0, v.frame_id = r.str();
    return v;
  });
}

Bytes encode(const Features& v) {
  return write([&](Writer& w) {
    w.count(v.keypoints.size());
    for (const auto& k : v.keypoints)
      w.f32(k.pt.x), w.f32(k.pt.y), w.f32(k.size), w.f32(k.angle), w.f32(k.response), w.i32(k.octave), w.i32(k.class_id);
    w.mat(v.descriptors), w.size(v.image_size);
    w.i32(v.roi.x), w.i32(v.roi.y), w.i32(v.roi.width), w.i32(v.roi.height), w.str(v.frame_id);
  });
}
template <>
Features decode<Features>(const Bytes& b) {
  return read<Features>(b, [](Reader& r) {
    Features v;
    v.keypoints.resize(r.count(28));
    for (auto& k : v.keypoints)
      k.pt.x = r.f32(), k.pt.y = r.f32(), k.size = r.f32(), k.angle = r.f32(), k.response = r.f32(), k.octave = r.i32(),
      k.class_id = r.i32();
    v.descriptors = r.mat(), v.image_size = r.size();
    v.roi.x = r.i32(), v.roi.y = r.i32(), v.roi.width = r.i32(), v.roi.height = r.i32(), v.frame_id = r.str();
    return v;
  });
}

Bytes encode(const Contours& v) {
  return write([&](Writer& w) {
    w.count(v.items.size());
    for (const auto& c : v.items) {
      w.count(c.size());
      for (const auto& p : c) w.i32(p.x), w.i32(p.y);
    }
    w.size(v.image_size), w.str(v.frame_id);
  });
}
template <>
Contours decode<Contours>(const Bytes& b) {
  return read<Contours>(b, [](Reader& r) {
    Contours v;
    v.items.resize(r.count(4));
    for (auto& c : v.items) {
      c.resize(r.count(8));
      for (auto& p : c) p.x = r.i32(), p.y = r.i32();
    }
    v.image_size = r.size(), v.frame_id = r.str();
    return v;
  });
}

Bytes encode(const Disparity& v) {
  return write([&](Writer& w) { w.mat(v.disparity), w.f64(v.focal_px), w.f64(v.baseline_m), w.str(v.frame_id), w.camera(v.camera); });
}
template <>
Disparity decode<Disparity>(const Bytes& b) {
  return read<Disparity>(b, [](Reader& r) {
    Disparity v;
    v.disparity = r.mat(), v.focal_px = r.f64(), v.baseline_m = r.f64(), v.frame_id = r.str(), v.camera = r.camera();
    return v;
  });
}

}  // namespace graspflow::ros_bridge
