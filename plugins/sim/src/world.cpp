#include "world.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace graspflow::sim {

namespace {

// 30 s at the scenes' 2 ms step: covers any sensor lag, also behind an arm that stepped a whole
// pick ahead of the sensors (a few MB of positions).
constexpr std::size_t kHistorySteps = 15000;
constexpr int kApartDraws = 50;  // keep_apart: draws per object

[[noreturn]] void throw_mujoco_error(const char* message) {
  // MuJoCo's default handler calls exit(); a graph must fail with a message instead. MuJoCo's C
  // code is compiled with unwind tables on this platform, so the exception can pass through it.
  throw SimError(std::string("MuJoCo error: ") + message);
}

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory (a stray
// file in whatever folder a graph runs from) and says nothing on the console. Warnings (e.g. an
// unstable simulation, reset by MuJoCo) go to stderr instead, the first few of a process only:
// an unstable scene warns on every step.
void print_mujoco_warning(const char* message) {
  static std::atomic<int> count{0};
  const int n = ++count;
  if (n <= 3) std::fprintf(stderr, "sim: MuJoCo warning: %s\n", message);
  if (n == 3) std::fprintf(stderr, "sim: further MuJoCo warnings of this process are not shown\n");
}

Eigen::Isometry3d pose_from(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  T.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(mat);
  return T;
}

// Half extents of a geom in its own frame (planes and height fields are scenery: none).
bool geom_half_extents(const mjModel* m, int g, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID: hi = Eigen::Vector3d(s[0], s[1], s[2]); break;
    case mjGEOM_SPHERE: hi = Eigen::Vector3d::Constant(s[0]); break;
    case mjGEOM_CAPSULE: hi = Eigen::Vector3d(s[0], s[0], s[1] + s[0]); break;
    case mjGEOM_CYLINDER: hi = Eigen::Vector3d(s[0], s[0], s[1]); break;
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      lo = Eigen::Vector3d::Constant(1e9);
      hi = Eigen::Vector3d::Constant(-1e9);
      for (int i = 0; i < m->mesh_vertnum[mesh]; ++i)
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], double(v[3 * i + k]));
          hi[k] = std::max(hi[k], double(v[3 * i + k]));
        }
      return true;
    }
    default: return false;
  }
  lo = -hi;
  return true;
}

}  // namespace

void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = print_mujoco_warning;
  });
}

std::string WorldOptions::str() const {
  std::ostringstream s;
  s << "seed " << seed << ", pose_jitter " << pose_jitter_m << " m, yaw_jitter " << yaw_jitter_deg
    << " deg, light_jitter " << light_jitter << ", texture_jitter " << texture_jitter << ", path_jitter " << path_jitter_m
    << " m" << (keep_apart ? ", keep_apart" : "");
  return s.str();
}

World::World(const std::string& scene_file, const WorldOptions& options)
    : scene_file_(scene_file), options_(options) {
  install_error_handler();
  if (!std::filesystem::is_regular_file(scene_file))
    throw SimError("scene file '" + scene_file + "' does not exist");
  char error[1000] = "";
  model_ = mj_loadXML(scene_file.c_str(), nullptr, error, sizeof(error));
  if (!model_) throw SimError("cannot load scene '" + scene_file + "': " + error);
  // Segmentation masks need exact per-pixel ids: multisampling would blend them at edges.
  model_->vis.quality.offsamples = 0;
  data_ = mj_makeData(model_);
  try {
    read_initial_joints();
    find_actuated_dofs();
    find_objects();
    read_waypoints();
    read_materials();
    apply_placements();
    start_paths_late();
    randomise();
    apply_waypoints(0);
    mj_forward(model_, data_);
    record_state();
  } catch (...) {
    // A constructor that throws runs no destructor: free the model here (a bad 'place' entry).
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
}

World::~World() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

DataPtr World::make_data() const { return DataPtr(mj_makeData(model_)); }

std::vector<std::string> World::names(mjtObj type) const {
  int n = 0;
  switch (type) {
    case mjOBJ_CAMERA: n = model_->ncam; break;
    case mjOBJ_BODY: n = model_->nbody; break;
    case mjOBJ_GEOM: n = model_->ngeom; break;
    default: break;
  }
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i)
    if (const char* name = mj_id2name(model_, type, i)) out.emplace_back(name);
  return out;
}

void World::find_objects() {
  mj_forward(model_, data_);  // geom poses relative to their object bodies come from a forward pass
  geom_object_.assign(model_->ngeom, -1);
  for (int b = 1; b < model_->nbody; ++b) {
    const char* name = mj_id2name(model_, mjOBJ_BODY, b);
    if (!name || std::string(name).rfind("obj_", 0) != 0) continue;
    SimObject obj;
    obj.id = std::string(name).substr(4);
    obj.body = b;
    const Eigen::Isometry3d body_T_world = body_pose(data_, b).inverse();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (int g = 0; g < model_->ngeom; ++g) {
      int owner = model_->geom_bodyid[g];
      while (owner > 0 && owner != b) owner = model_->body_parentid[owner];
      if (owner != b) continue;
      obj.geoms.push_back(g);
      Eigen::Vector3d glo, ghi;
      if (!geom_half_extents(model_, g, glo, ghi)) continue;
      const Eigen::Isometry3d body_T_geom =
          body_T_world * pose_from(data_->geom_xpos + 3 * g, data_->geom_xmat + 9 * g);
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? ghi.x() : glo.x(), c & 2 ? ghi.y() : glo.y(), c & 4 ? ghi.z() : glo.z());
        const Eigen::Vector3d p = body_T_geom * corner;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    if (hi.x() >= lo.x()) {
      obj.size = hi - lo;
      obj.center = 0.5 * (hi + lo);
    }
    for (int g : obj.geoms) geom_object_[g] = static_cast<int>(objects_.size());
    objects_.push_back(std::move(obj));
  }
}

// <numeric name="qpos:JOINT" data="value"/> sets a hinge or slide joint's initial position (rad
// or m): where an arm stands when the graph starts. Every joint actuator's control starts at its
// joint's position, so an arm nobody commands holds its initial pose (position servos, as on a
// powered robot) instead of moving to 0.
void World::read_initial_joints() {
  for (int i = 0; i < model_->nnumeric; ++i) {
    const char* name = mj_id2name(model_, mjOBJ_NUMERIC, i);
    if (!name || std::string(name).rfind("qpos:", 0) != 0) continue;
    const std::string joint = std::string(name).substr(5);
    const int j = mj_name2id(model_, mjOBJ_JOINT, joint.c_str());
    if (j < 0 || (model_->jnt_type[j] != mjJNT_HINGE && model_->jnt_type[j] != mjJNT_SLIDE))
      throw SimError("scene '" + scene_file_ + "': numeric '" + name + "' names '" + joint +
                     "', which is not a hinge or slide joint");
    if (model_->numeric_size[i] != 1)
      throw SimError("scene '" + scene_file_ + "': numeric '" + name + "' must hold one value");
    data_->qpos[model_->jnt_qposadr[j]] = model_->numeric_data[model_->numeric_adr[i]];
  }
  for (const auto& [joint, value] : options_.joints) {
    const int j = mj_name2id(model_, mjOBJ_JOINT, joint.c_str());
    if (j < 0 || (model_->jnt_type[j] != mjJNT_HINGE && model_->jnt_type[j] != mjJNT_SLIDE))
      throw SimError("parameter 'joints': scene '" + scene_file_ + "' has no hinge or slide joint '" + joint + "'");
    if (!std::isfinite(value)) throw SimError("parameter 'joints': joint '" + joint + "' is given no finite value");
    data_->qpos[model_->jnt_qposadr[j]] = value;
  }
  for (int a = 0; a < model_->nu; ++a) {
    if (model_->actuator_trntype[a] != mjTRN_JOINT) continue;
    const int j = model_->actuator_trnid[2 * a];
    double q = data_->qpos[model_->jnt_qposadr[j]];
    if (model_->actuator_ctrllimited[a])
      q = std::clamp(q, double(model_->actuator_ctrlrange[2 * a]), double(model_->actuator_ctrlrange[2 * a + 1]));
    data_->ctrl[a] = q;
  }
}

void World::find_actuated_dofs() {
  for (int a = 0; a < model_->nu; ++a)
    if (model_->actuator_trntype[a] == mjTRN_JOINT) {
      const int j = model_->actuator_trnid[2 * a];
      if (model_->jnt_type[j] == mjJNT_HINGE || model_->jnt_type[j] == mjJNT_SLIDE)
        actuated_dofs_.push_back(model_->jnt_dofadr[j]);
    }
}

void World::read_waypoints() {
  for (int i = 0; i < model_->nnumeric; ++i) {
    const char* name = mj_id2name(model_, mjOBJ_NUMERIC, i);
    if (!name || std::string(name).rfind("waypoints:", 0) != 0) continue;
    const std::string body = std::string(name).substr(10);
    const int b = body_id(body);
    if (b < 0 || model_->body_mocapid[b] < 0)
      throw SimError("scene '" + scene_file_ + "': numeric '" + name + "' names '" + body +
                     "', which is not a mocap body");
    const int n = model_->numeric_size[i];
    if (n < 4 || n % 4 != 0)
      throw SimError("scene '" + scene_file_ + "': numeric '" + name + "' must hold t x y z quadruples");
    Waypoints w;
    w.mocap = model_->body_mocapid[b];
    const mjtNum* v = model_->numeric_data + model_->numeric_adr[i];
    for (int k = 0; k < n; k += 4) {
      w.t.push_back(v[k]);
      w.p.emplace_back(v[k + 1], v[k + 2], v[k + 3]);
    }
    waypoints_.push_back(std::move(w));
  }
}

void World::read_materials() {
  geom_material_.assign(std::size_t(model_->ngeom), std::nullopt);
  // Three levels, most specific last so that it wins: object id, body, geom.
  std::vector<std::pair<int, std::pair<std::string, SurfaceMaterial>>> declared;
  for (int i = 0; i < model_->nnumeric; ++i) {
    const char* raw = mj_id2name(model_, mjOBJ_NUMERIC, i);
    if (!raw || std::string(raw).rfind("material:", 0) != 0) continue;
    const std::string name(raw), target = name.substr(9);
    const mjtNum* v = model_->numeric_data + model_->numeric_adr[i];
    if (model_->numeric_size[i] != 2 || !(v[0] >= 0 && v[0] <= 1) || !(v[1] >= 0 && v[1] <= 1))
      throw SimError("scene '" + scene_file_ + "': numeric '" + name +
                     "' must hold two values in [0, 1]: reflectance roughness");
    const SurfaceMaterial m{v[0], v[1]};
    int level = -1;
    if (mj_name2id(model_, mjOBJ_GEOM, target.c_str()) >= 0) level = 2;
    else if (body_id(target) >= 0) level = 1;
    else if (std::any_of(objects_.begin(), objects_.end(), [&](const SimObject& o) { return o.id == target; })) level = 0;
    if (level < 0)
      throw SimError("scene '" + scene_file_ + "': numeric '" + name + "' names '" + target +
                     "', which is no geom, body or object (obj_ body without the prefix)");
    declared.push_back({level, {target, m}});
  }
  std::stable_sort(declared.begin(), declared.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [level, entry] : declared) {
    const auto& [target, m] = entry;
    for (int g = 0; g < model_->ngeom; ++g) {
      bool match = false;
      if (level == 2) match = target == (mj_id2name(model_, mjOBJ_GEOM, g) ? mj_id2name(model_, mjOBJ_GEOM, g) : "");
      else if (level == 1) match = model_->geom_bodyid[g] == body_id(target);
      else match = geom_object_[std::size_t(g)] >= 0 && objects_[std::size_t(geom_object_[std::size_t(g)])].id == target;
      if (match) geom_material_[std::size_t(g)] = m;
    }
  }
}

// Piecewise-linear in time, held at the ends: a slow, repeatable "hand" motion.
Eigen::Vector3d World::path_position(const Waypoints& w, double time) {
  if (time <= w.t.front()) return w.p.front();
  for (std::size_t k = 1; k < w.t.size(); ++k)
    if (time < w.t[k]) {
      const double a = (time - w.t[k - 1]) / std::max(1e-12, w.t[k] - w.t[k - 1]);
      return (1 - a) * w.p[k - 1] + a * w.p[k];
    }
  return w.p.back();
}

void World::apply_waypoints(double time) {
  for (const auto& w : waypoints_) {
    const Eigen::Vector3d p = path_position(w, time + options_.path_start_s);
    for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * w.mocap + k] = p[k];
  }
}

void World::apply_placements() {
  for (const auto& pl : options_.place) {
    const SimObject* obj = nullptr;
    std::string known;
    for (const auto& o : objects_) {
      known += (known.empty() ? "" : ", ") + o.id;
      if (o.id == pl.id) obj = &o;
    }
    if (!obj) throw SimError("cannot place '" + pl.id + "': no such object in '" + scene_file_ + "' (objects: " + known + ")");
    const int j = model_->body_jntadr[obj->body];
    if (j < 0 || model_->jnt_type[j] != mjJNT_FREE) throw SimError("cannot place '" + pl.id + "': it has no free joint");
    mjtNum* q = data_->qpos + model_->jnt_qposadr[j];
    q[0] = pl.x;
    q[1] = pl.y;
    if (pl.yaw_deg == pl.yaw_deg) {
      const Eigen::Quaterniond r(Eigen::AngleAxisd(pl.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
      q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
    }
  }
}

void World::jitter_paths() {
  if (options_.path_jitter_m <= 0) return;
  // Its own stream: adding path jitter leaves the other draws of a seed unchanged.
  std::mt19937_64 rng(options_.seed ^ 0x9E3779B97F4A7C15ull);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (auto& w : waypoints_) {
    const Eigen::Vector3d d(options_.path_jitter_m * unit(rng), options_.path_jitter_m * unit(rng),
                            options_.path_jitter_m * unit(rng));
    for (auto& p : w.p) p += d;
    shift_welded(w.mocap, d);
  }
}

// Free objects welded to the mocap body move with it, so the weld holds them where it did.
void World::shift_welded(int mocap, const Eigen::Vector3d& d) {
  for (int e = 0; e < model_->neq; ++e) {
    if (model_->eq_type[e] != mjEQ_WELD) continue;
    const int b1 = model_->eq_obj1id[e], b2 = model_->eq_obj2id[e];
    const int other = model_->body_mocapid[b2] == mocap ? b1 : model_->body_mocapid[b1] == mocap ? b2 : -1;
    if (other < 0) continue;
    const int j = model_->body_jntadr[other];
    if (j < 0 || model_->jnt_type[j] != mjJNT_FREE) continue;
    mjtNum* q = data_->qpos + model_->jnt_qposadr[j];
    for (int k = 0; k < 3; ++k) q[k] += d[k];
  }
}

// path_start: the objects welded to a path start where its body is at that time, not at t = 0.
void World::start_paths_late() {
  if (options_.path_start_s <= 0) return;
  for (const auto& w : waypoints_) {
    const Eigen::Vector3d at0 = path_position(w, 0), at_start = path_position(w, options_.path_start_s);
    shift_welded(w.mocap, at_start - at0);
  }
}

void World::randomise() {
  if (!options_.randomised()) return;
  jitter_paths();
  std::mt19937_64 rng(options_.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<char> drawn(static_cast<std::size_t>(model_->nbody), 0);  // bodies already put down
  // How deep `body` goes into the scenery (bodies without a free joint) or into a body drawn
  // before it, m (0: not at all, or by less than 0.5 mm).
  auto penetration = [&](int body) {
    mj_forward(model_, data_);
    double deepest = 0;
    for (int c = 0; c < data_->ncon; ++c) {
      const mjContact& con = data_->contact[c];
      if (con.dist > -0.0005) continue;
      const int b1 = model_->body_rootid[model_->geom_bodyid[con.geom1]];
      const int b2 = model_->body_rootid[model_->geom_bodyid[con.geom2]];
      if (b1 != body && b2 != body) continue;
      const int other = b1 == body ? b2 : b1;
      const int j = model_->body_jntadr[other];
      const bool scenery = other == 0 || j < 0 || model_->jnt_type[j] != mjJNT_FREE;
      if (scenery || drawn[static_cast<std::size_t>(other)]) deepest = std::max(deepest, -double(con.dist));
    }
    return deepest;
  };
  for (const auto& obj : objects_) {
    const int j = model_->body_jntadr[obj.body];
    if (j < 0 || model_->jnt_type[j] != mjJNT_FREE) continue;
    mjtNum* q = data_->qpos + model_->jnt_qposadr[j];
    const std::array<mjtNum, 7> scene_pose{q[0], q[1], q[2], q[3], q[4], q[5], q[6]};
    std::array<mjtNum, 7> best{};
    double best_depth = std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < (options_.keep_apart ? kApartDraws : 1); ++attempt) {
      std::copy(scene_pose.begin(), scene_pose.end(), q);
      q[0] += options_.pose_jitter_m * unit(rng);
      q[1] += options_.pose_jitter_m * unit(rng);
      const double yaw = options_.yaw_jitter_deg * M_PI / 180.0 * unit(rng);
      const Eigen::Quaterniond rotated =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
      q[3] = rotated.w(), q[4] = rotated.x(), q[5] = rotated.y(), q[6] = rotated.z();
      if (!options_.keep_apart) break;
      const double depth = penetration(obj.body);
      if (depth < best_depth) best_depth = depth, std::copy(q, q + 7, best.begin());
      if (depth == 0) break;
    }
    if (options_.keep_apart) std::copy(best.begin(), best.end(), q);  // the least deep of the draws
    drawn[static_cast<std::size_t>(obj.body)] = 1;
  }
  for (int l = 0; l < model_->nlight; ++l) {
    const double s = 1.0 + options_.light_jitter * unit(rng);
    for (int k = 0; k < 3; ++k) model_->light_diffuse[3 * l + k] = float(model_->light_diffuse[3 * l + k] * s);
  }
  if (options_.texture_jitter <= 0) return;
  // Drawn after poses and lights, so that adding texture jitter leaves those draws unchanged.
  auto jitter = [&](float v) { return float(std::clamp(v * (1.0 + options_.texture_jitter * unit(rng)), 0.0, 1.0)); };
  std::set<int> done;  // a material shared by two objects is changed once
  for (const auto& obj : objects_) {
    for (int g = 0; g < model_->ngeom; ++g) {
      if (model_->geom_bodyid[g] != obj.body) continue;
      const int mat = model_->geom_matid[g];
      if (mat < 0) {
        for (int k = 0; k < 3; ++k) model_->geom_rgba[4 * g + k] = jitter(model_->geom_rgba[4 * g + k]);
        continue;
      }
      if (!done.insert(mat).second) continue;
      for (int k = 0; k < 3; ++k) model_->mat_rgba[4 * mat + k] = jitter(model_->mat_rgba[4 * mat + k]);
      const double repeat = 1.0 + options_.texture_jitter * unit(rng);
      for (int k = 0; k < 2; ++k) model_->mat_texrepeat[2 * mat + k] = float(model_->mat_texrepeat[2 * mat + k] * repeat);
    }
  }
}

void World::record_state() {
  State s;
  s.step = step_;
  s.qpos.assign(data_->qpos, data_->qpos + model_->nq);
  s.mocap_pos.assign(data_->mocap_pos, data_->mocap_pos + 3 * model_->nmocap);
  s.mocap_quat.assign(data_->mocap_quat, data_->mocap_quat + 4 * model_->nmocap);
  history_.push_back(std::move(s));
  while (history_.size() > kHistorySteps) history_.pop_front();
}

int World::add_controller(Controller controller) {
  std::lock_guard<std::mutex> lock(mutex_);
  controllers_[next_controller_] = std::move(controller);
  return next_controller_++;
}

void World::remove_controller(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  controllers_.erase(id);
}

double World::time() {
  std::lock_guard<std::mutex> lock(mutex_);
  return double(step_) * timestep();
}

bool World::advance_until(const std::function<bool(const mjModel*, const mjData*)>& done, double max_seconds) {
  const auto steps = std::int64_t(std::ceil(std::max(0.0, max_seconds) / timestep() - 1e-9));
  for (std::int64_t i = 0; i < steps; ++i) {
    std::lock_guard<std::mutex> lock(mutex_);
    step_to(step_ + 1);
    if (done && done(model_, data_)) return true;
  }
  return false;
}

void World::step_to(std::int64_t step) {
  while (step_ < step) {
    apply_waypoints(step_ * timestep());
    for (auto& [id, controller] : controllers_) controller(model_, data_, double(step_) * timestep());
    // Gravity (and Coriolis) compensation of actuated joints, as a robot controller does: the
    // bias force of the last step's forward pass, one 2 ms step old, is close enough.
    for (int dof : actuated_dofs_) data_->qfrc_applied[dof] = data_->qfrc_bias[dof];
    mj_step(model_, data_);
    ++step_;
    apply_waypoints(step_ * timestep());
    record_state();
  }
}

const World::State& World::state_of(std::int64_t step) const {
  if (step <= history_.front().step) return history_.front();
  if (step >= history_.back().step) return history_.back();
  return history_[static_cast<std::size_t>(step - history_.front().step)];
}

void World::copy_state(const State& s, mjData* out) const {
  std::copy(s.qpos.begin(), s.qpos.end(), out->qpos);
  std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), out->mocap_pos);
  std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), out->mocap_quat);
  out->time = double(s.step) * timestep();
}

void World::state_at(std::int64_t t_ns, mjData* out) {
  const auto step = static_cast<std::int64_t>(std::llround(double(t_ns) * 1e-9 / timestep()));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (step > step_) step_to(step);
    copy_state(state_of(step), out);
  }
  // Positions only (no dynamics): what the renderer and the ground truth need.
  mj_kinematics(model_, out);
  mj_comPos(model_, out);
  mj_camlight(model_, out);
}

bool World::recorded_state_at(std::int64_t t_ns, mjData* out) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::int64_t step = step_;
    if (t_ns != kNewest) {
      step = static_cast<std::int64_t>(std::llround(double(t_ns) * 1e-9 / timestep()));
      if (step > step_ || step < history_.front().step) return false;
    }
    copy_state(state_of(step), out);
  }
  mj_kinematics(model_, out);
  return true;
}

Eigen::Isometry3d World::body_pose(const mjData* d, int body) const {
  return pose_from(d->xpos + 3 * body, d->xmat + 9 * body);
}

Eigen::Isometry3d World::camera_optical_pose(const mjData* d, int camera) const {
  Eigen::Isometry3d T = pose_from(d->cam_xpos + 3 * camera, d->cam_xmat + 9 * camera);
  T.linear() = T.linear() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return T;
}

}  // namespace graspflow::sim
