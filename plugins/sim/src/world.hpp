// World: one MuJoCo model + data, shared by every sim node and sim arm of a graph through the
// graph's `sim_world` resource, with one physics clock. Simulation time is the packet timestamp
// (ns): a sensor asking for time t advances the physics to t (if no other node did already) and
// renders the state at t.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>


namespace graspflow::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Seeded randomisation of the initial state (same seed -> same world -> same frames).
struct WorldOptions {
  std::uint64_t seed = 0;
  double pose_jitter_m = 0;     // uniform +-jitter added to x and y of every free object
  double yaw_jitter_deg = 0;    // uniform +-jitter of every free object's rotation about world z
  // Pose jitter that keeps the objects apart: an object whose drawn pose puts it into one drawn
  // before it or into the scenery (penetration > 0.5 mm) is drawn again, up to 50 times (then the
  // least deep draw is kept). Off by
  // default: it changes the draws of the seeds that overlap (a rendered dataset's seeds).
  bool keep_apart = false;
  double light_jitter = 0;      // relative: each light's diffuse colour scaled by U(1-j, 1+j)
  // Relative: each object's appearance — its materials' colour (per channel) and texture repeat
  // (the pattern's scale), or its geom colour without a material — scaled by U(1-j, 1+j).
  double texture_jitter = 0;
  // Uniform +-jitter (m, per axis) of one offset per scripted mocap path ("waypoints:BODY"): the
  // whole path moves by it, and so do the free objects welded to that body (the handed-over box).
  double path_jitter_m = 0;
  // Seconds into the scripted paths at which the world starts (the handover's hand: 20 starts it
  // holding the box still). Not a randomisation.
  double path_start_s = 0;
  // Objects put at a given place before the randomisation (an error analysis at known positions):
  // world x, y in metres, the height as in the scene; yaw in degrees about z (NaN: as in the scene).
  struct Placement {
    std::string id;
    double x = 0, y = 0, yaw_deg = 0;
    bool operator==(const Placement& o) const {
      return id == o.id && x == o.x && y == o.y && (yaw_deg == o.yaw_deg || (yaw_deg != yaw_deg && o.yaw_deg != o.yaw_deg));
    }
  };
  std::vector<Placement> place;
  // Initial joint positions (rad or m) that replace the scene's qpos numerics, by MJCF joint name:
  // where an arm stands when the world starts (a dataset shot from another pose of the arm).
  std::vector<std::pair<std::string, double>> joints;
  bool operator==(const WorldOptions& o) const {
    return seed == o.seed && pose_jitter_m == o.pose_jitter_m && yaw_jitter_deg == o.yaw_jitter_deg &&
           light_jitter == o.light_jitter && texture_jitter == o.texture_jitter && path_jitter_m == o.path_jitter_m &&
           path_start_s == o.path_start_s && place == o.place && keep_apart == o.keep_apart &&
           joints == o.joints;
  }
  bool randomised() const {
    return pose_jitter_m > 0 || yaw_jitter_deg > 0 || light_jitter > 0 || texture_jitter > 0 || path_jitter_m > 0;
  }
  std::string str() const;
};

// An object ground truth is reported for: a body whose name starts with "obj_" (id = the rest).
struct SimObject {
  std::string id;
  int body = -1;
  std::vector<int> geoms;          // geoms of the body and of its descendants
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // bounding-box extents in the body frame
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // bounding-box centre in the body frame
};

// Surface properties the realistic sensor models use (per geom, from the scene's
// <numeric name="material:NAME" data="reflectance roughness"/>, NAME a geom, a body or an object id).
struct SurfaceMaterial {
  double reflectance = 0.5;  // diffuse reflectance, 0..1 (white paper ~0.8, black cloth ~0.03)
  double roughness = 1.0;    // 1: matte (Lambertian); towards 0: glossy, most light in a mirror lobe
};

// mjData with RAII, for the per-node render copies of the state.
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

class World {
 public:
  // Loads and compiles the MJCF file; throws SimError with MuJoCo's message.
  World(const std::string& scene_file, const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const mjModel* model() const { return model_; }
  const std::string& scene_file() const { return scene_file_; }
  const WorldOptions& options() const { return options_; }
  double timestep() const { return model_->opt.timestep; }
  // Near and far clipping planes of the model in metres (visual/map znear, zfar times the extent).
  double znear() const { return model_->vis.map.znear * model_->stat.extent; }
  double zfar() const { return model_->vis.map.zfar * model_->stat.extent; }

  // Advances the physics to simulation time t_ns (if not there yet) and copies the state at t_ns
  // into `out`, with positions, cameras and lights computed. Requests for times that are already
  // past are served from a history of recent states, so sensors running at different rates or
  // lagging on another thread still see the state of their own timestamp.
  void state_at(std::int64_t t_ns, mjData* out);
  // The same without stepping: false (and `out` untouched) when t_ns is later than the newest
  // state or older than the history; kNewest: the newest state. For lookups that must not move
  // the physics (the robot's frames at a frame's timestamp, sim_frames).
  static constexpr std::int64_t kNewest = std::numeric_limits<std::int64_t>::min();
  bool recorded_state_at(std::int64_t t_ns, mjData* out);
  DataPtr make_data() const;

  // Runs fn(model, data) under the world lock: arms write controls, read contacts.
  template <class F>
  auto with_data(F&& fn) {
    std::lock_guard<std::mutex> lock(mutex_);
    return fn(model_, data_);
  }

  // A controller sets actuator controls (data->ctrl) before every physics step from the
  // simulation time of that step. Whoever steps the world (a sensor asking for a later time, an
  // arm waiting for its motion) runs every controller, under the world lock, so the physics is
  // the same whichever node happened to step it. Returns an id for remove_controller.
  using Controller = std::function<void(const mjModel*, mjData*, double time)>;
  int add_controller(Controller controller);
  void remove_controller(int id);

  // Simulation time of the physics, s (the newest state; sensors may still render older ones).
  double time();
  // Steps the physics until done(model, data) holds after a step, or for at most max_seconds of
  // simulation time; true when done. The lock is taken per step, so sensors on other threads
  // render and step in between.
  bool advance_until(const std::function<bool(const mjModel*, const mjData*)>& done, double max_seconds);
  // Steps the physics forward by `seconds` of simulation time.
  void advance(double seconds) { advance_until(nullptr, seconds); }

  const std::vector<SimObject>& objects() const { return objects_; }
  // Index into objects() of each geom (-1 for scenery).
  const std::vector<int>& geom_object() const { return geom_object_; }

  // The material declared for a geom (the geom's own, else its body's, else its object's); nullopt
  // when the scene declares none for it.
  const std::optional<SurfaceMaterial>& geom_material(int geom) const { return geom_material_[std::size_t(geom)]; }

  int camera_id(const std::string& name) const { return mj_name2id(model_, mjOBJ_CAMERA, name.c_str()); }
  int body_id(const std::string& name) const { return mj_name2id(model_, mjOBJ_BODY, name.c_str()); }
  std::vector<std::string> names(mjtObj type) const;

  // Poses in the world frame computed in `d` (a state from state_at).
  Eigen::Isometry3d body_pose(const mjData* d, int body) const;
  // The optical frame (z forward, x right, y down) of a model camera; MuJoCo cameras look along
  // their -z with y up, so the optical frame is the camera frame turned 180 degrees about x.
  Eigen::Isometry3d camera_optical_pose(const mjData* d, int camera) const;
  double camera_fovy_deg(int camera) const { return model_->cam_fovy[camera]; }

 private:
  struct State {
    std::int64_t step = 0;
    std::vector<mjtNum> qpos, mocap_pos, mocap_quat;
  };
  struct Waypoints {  // scripted mocap motion from <numeric name="waypoints:BODY" data="t x y z ...">
    int mocap = -1;
    std::vector<double> t;
    std::vector<Eigen::Vector3d> p;
  };
  static Eigen::Vector3d path_position(const Waypoints& w, double time);
  void apply_placements();  // throws SimError for an unknown or fixed object
  void randomise();
  void jitter_paths();  // path_jitter_m, from its own random stream
  void start_paths_late();  // path_start_s: welded objects moved to where their path is then
  void shift_welded(int mocap, const Eigen::Vector3d& d);
  void read_initial_joints();
  void find_actuated_dofs();
  void find_objects();
  void read_waypoints();
  void read_materials();  // throws SimError for a malformed or dangling material:NAME
  void apply_waypoints(double time);
  void record_state();
  void step_to(std::int64_t step);
  const State& state_of(std::int64_t step) const;
  void copy_state(const State& s, mjData* out) const;  // positions, mocap, time (under the lock)

  std::string scene_file_;
  WorldOptions options_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::mutex mutex_;
  std::int64_t step_ = 0;  // physics steps taken; sim time = step_ * timestep
  std::deque<State> history_;
  std::vector<SimObject> objects_;
  std::vector<int> geom_object_;
  std::vector<Waypoints> waypoints_;
  std::vector<std::optional<SurfaceMaterial>> geom_material_;
  std::map<int, Controller> controllers_;
  std::vector<int> actuated_dofs_;  // gravity-compensated: dofs driven by a joint actuator
  int next_controller_ = 0;
};

// Installs a MuJoCo error handler that throws SimError instead of exiting the process (once).
void install_error_handler();

}  // namespace graspflow::sim
