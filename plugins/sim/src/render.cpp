#include "render.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cmath>
#include <limits>
#include <mutex>

namespace graspflow::sim {

namespace {

// One lock for all GL work: MuJoCo's GL function table is process-global, and each call makes
// its renderer's OSMesa context current on the calling thread first.
std::mutex& gl_mutex() {
  static std::mutex m;
  return m;
}

constexpr int kMaxSceneGeoms = 4000;

// MuJoCo loads its GL functions itself: it looks for a GL library already in the process and
// resolves its *GetProcAddress through the global symbol scope. A plugin is dlopen()ed with
// RTLD_LOCAL, so libOSMesa (our dependency) is not in that scope and MuJoCo falls back to libGLX's
// entry points, which do nothing without an X display ("gladLoadGL error"). Promoting the
// already-loaded libOSMesa to RTLD_GLOBAL makes MuJoCo pick OSMesa.
void make_osmesa_global() {
  static std::once_flag once;
  std::call_once(once, [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&OSMesaGetProcAddress), &info) && info.dli_fname)
      dlopen(info.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
  });
}

}  // namespace

CameraModel camera_model_from_fovy(int width, int height, double fovy_deg) {
  CameraModel cam;
  cam.width = width;
  cam.height = height;
  cam.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  cam.fx = cam.fy;
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  return cam;
}

struct Renderer::Impl {
  World& world;
  int max_w, max_h;
  OSMesaContext context = nullptr;
  unsigned char window[4 * 4 * 4] = {};  // the default framebuffer is unused: MuJoCo renders into its FBO
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext con;
  std::vector<unsigned char> rgb;
  std::vector<float> depth;

  explicit Impl(World& w, int width, int height) : world(w), max_w(width), max_h(height) {}

  void make_current() {
    if (!OSMesaMakeCurrent(context, window, GL_UNSIGNED_BYTE, 4, 4))
      throw SimError("cannot make the OSMesa context current");
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
  }
  void set_view(const RenderRequest& r) {
    const Eigen::Vector3d pos = r.world_T_optical.translation();
    const Eigen::Vector3d forward = r.world_T_optical.linear().col(2);
    const Eigen::Vector3d up = -r.world_T_optical.linear().col(1);
    const double near = world.znear(), far = world.zfar();
    const double top = near * std::tan(0.5 * r.fovy_deg * M_PI / 180.0);
    for (auto& c : scene.camera) {
      for (int k = 0; k < 3; ++k) {
        c.pos[k] = float(pos[k]);
        c.forward[k] = float(forward[k]);
        c.up[k] = float(up[k]);
      }
      c.frustum_center = 0;
      c.frustum_top = float(top);
      c.frustum_bottom = float(-top);
      c.frustum_near = float(near);
      c.frustum_far = float(far);
    }
  }
  // Renders the current scene; returns the pixels bottom row first (OpenGL's order).
  void draw(const RenderRequest& r, bool segmentation, bool want_depth) {
    scene.flags[mjRND_SEGMENT] = segmentation;
    scene.flags[mjRND_IDCOLOR] = segmentation;
    const mjrRect viewport{0, 0, r.width, r.height};
    mjr_render(viewport, &scene, &con);
    rgb.resize(std::size_t(r.width) * r.height * 3);
    depth.resize(want_depth ? std::size_t(r.width) * r.height : 0);
    mjr_readPixels(rgb.data(), want_depth ? depth.data() : nullptr, viewport, &con);
    scene.flags[mjRND_SEGMENT] = 0;
    scene.flags[mjRND_IDCOLOR] = 0;
  }
  // Segmentation colours encode the scene geom index + 1 (MuJoCo's mjRND_IDCOLOR).
  int decode(std::size_t pixel) const {
    const unsigned char* c = &rgb[3 * pixel];
    return int(c[0]) + 256 * int(c[1]) + 65536 * int(c[2]) - 1;
  }
};

Renderer::Renderer(World& world, int max_width, int max_height)
    : impl_(std::make_unique<Impl>(world, max_width, max_height)) {
  install_error_handler();
  make_osmesa_global();
  if (max_width <= 0 || max_height <= 0) throw SimError("render size must be positive");
  std::lock_guard<std::mutex> lock(gl_mutex());
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw SimError("cannot create an OSMesa GL context (is libOSMesa installed?)");
  mjv_defaultScene(&impl_->scene);
  mjv_defaultOption(&impl_->option);
  mjv_defaultCamera(&impl_->camera);
  mjr_defaultContext(&impl_->con);
  if (!OSMesaMakeCurrent(impl_->context, impl_->window, GL_UNSIGNED_BYTE, 4, 4)) {
    OSMesaDestroyContext(impl_->context);
    throw SimError("cannot make the OSMesa context current");
  }
  // mjr_makeContext sizes the offscreen framebuffer from the model's visual/global settings; the
  // model is otherwise read-only for rendering, and this happens under the GL lock.
  auto* model = const_cast<mjModel*>(world.model());
  model->vis.global.offwidth = std::max(model->vis.global.offwidth, max_width);
  model->vis.global.offheight = std::max(model->vis.global.offheight, max_height);
  mjv_makeScene(model, &impl_->scene, kMaxSceneGeoms);
  try {
    mjr_makeContext(model, &impl_->con, mjFONTSCALE_100);
  } catch (...) {
    mjv_freeScene(&impl_->scene);
    OSMesaDestroyContext(impl_->context);
    throw;
  }
  if (impl_->con.offWidth < max_width || impl_->con.offHeight < max_height) {
    mjr_freeContext(&impl_->con);
    mjv_freeScene(&impl_->scene);
    OSMesaDestroyContext(impl_->context);
    throw SimError("the GL offscreen buffer is smaller than the requested image");
  }
}

Renderer::~Renderer() {
  std::lock_guard<std::mutex> lock(gl_mutex());
  if (OSMesaMakeCurrent(impl_->context, impl_->window, GL_UNSIGNED_BYTE, 4, 4)) mjr_freeContext(&impl_->con);
  mjv_freeScene(&impl_->scene);
  OSMesaDestroyContext(impl_->context);
}

void Renderer::render(const mjData* data, const RenderRequest& r, RenderOutput& out) {
  if (r.width <= 0 || r.height <= 0 || r.width > impl_->max_w || r.height > impl_->max_h)
    throw SimError("render size " + std::to_string(r.width) + "x" + std::to_string(r.height) +
                   " outside this renderer's " + std::to_string(impl_->max_w) + "x" + std::to_string(impl_->max_h));
  std::lock_guard<std::mutex> lock(gl_mutex());
  Impl& im = *impl_;
  im.make_current();
  mjv_updateScene(im.world.model(), const_cast<mjData*>(data), &im.option, nullptr, &im.camera, mjCAT_ALL, &im.scene);
  im.set_view(r);
  const int W = r.width, H = r.height;
  if (r.color || r.depth) {
    im.draw(r, false, r.depth);
    if (r.color) {
      out.bgr.create(H, W, CV_8UC3);
      for (int y = 0; y < H; ++y) {
        const unsigned char* src = &im.rgb[std::size_t(H - 1 - y) * W * 3];
        auto* dst = out.bgr.ptr<cv::Vec3b>(y);
        for (int x = 0; x < W; ++x) dst[x] = cv::Vec3b(src[3 * x + 2], src[3 * x + 1], src[3 * x]);
      }
    }
    if (r.depth) {
      // Perspective depth buffer d in [0, 1] back to metric z: z = n f / (f - d (f - n)).
      const double n = im.world.znear(), f = im.world.zfar();
      out.depth.create(H, W, CV_32F);
      for (int y = 0; y < H; ++y) {
        const float* src = &im.depth[std::size_t(H - 1 - y) * W];
        auto* dst = out.depth.ptr<float>(y);
        for (int x = 0; x < W; ++x)
          dst[x] = src[x] >= 1.0f ? std::numeric_limits<float>::quiet_NaN()
                                  : float(n * f / (f - double(src[x]) * (f - n)));
      }
    }
  }
  if (r.segmentation) {
    im.draw(r, true, false);
    std::vector<int> geom_of(std::size_t(im.scene.ngeom), -1);
    for (int i = 0; i < im.scene.ngeom; ++i)
      if (im.scene.geoms[i].objtype == mjOBJ_GEOM) geom_of[std::size_t(im.scene.geoms[i].segid)] = im.scene.geoms[i].objid;
    out.segment.create(H, W, CV_32S);
    for (int y = 0; y < H; ++y) {
      auto* dst = out.segment.ptr<int>(y);
      for (int x = 0; x < W; ++x) {
        const int s = im.decode(std::size_t(H - 1 - y) * W + x);
        dst[x] = s >= 0 && s < int(geom_of.size()) ? geom_of[std::size_t(s)] : -1;
      }
    }
  }
}

std::vector<int> Renderer::unoccluded_pixels(const RenderRequest& r, const std::vector<std::vector<int>>& geom_sets) {
  std::lock_guard<std::mutex> lock(gl_mutex());
  Impl& im = *impl_;
  im.make_current();
  std::vector<mjvGeom> all(im.scene.geoms, im.scene.geoms + im.scene.ngeom);
  std::vector<int> counts;
  for (const auto& set : geom_sets) {
    int n = 0;
    for (const auto& g : all)
      if (g.objtype == mjOBJ_GEOM && std::find(set.begin(), set.end(), g.objid) != set.end()) im.scene.geoms[n++] = g;
    im.scene.ngeom = n;
    int pixels = 0;
    if (n > 0) {
      im.draw(r, true, false);
      for (std::size_t p = 0; p < std::size_t(r.width) * r.height; ++p) pixels += im.decode(p) >= 0;
    }
    counts.push_back(pixels);
  }
  std::copy(all.begin(), all.end(), im.scene.geoms);
  im.scene.ngeom = int(all.size());
  return counts;
}

}  // namespace graspflow::sim
