// placement_outcome: where the parts of a bin-picking run ended up, judged from the physics at
// the end of the run ([UR10e-binpick] §6: every part "released in a pattern in vertical position
// with the head on the ground"). A part counts as placed when it stands in a slot (its centre
// within `slot_radius` of a slot geom's centre, horizontally) with its axis within `max_tilt_deg`
// of vertical; head down when its head end is the lower one. A part laid in a lane of the tray
// (lane_prefix geoms, for the parts no socket takes) counts as placed when its centre is within
// `lane_radius` of the lane's centre and it lies flat (within max_tilt_deg of horizontal), and as
// placed right (with the head-down ones) when its head points along the lane geom's +x.
//
//   placed: {type: placement_outcome, params: {world: world}}
//   edges: [arm.state -> placed.state]
#include <algorithm>
#include <cmath>
#include <sstream>

#include "graspflow/types/grasp_targets.hpp"
#include "placement_outcome.hpp"

namespace graspflow::sim {

Contract PlacementOutcome::describe() {
  Contract c("Where the parts ended up at the end of the run: in a slot of the pattern, upright, head down "
             "([UR10e-binpick] §6); records parts, parts_placed, parts_placed_head_down and placement_success");
  c.input<ArmState>("state", "the arm's state after each target (only its timestamps are used: the run's clock)");
  c.resource<World>("world", "world", "the sim_world of the cell");
  c.param<std::string>("slot_prefix", "hole_", "scene geoms whose names start with this are the pattern's slots");
  c.param<std::vector<double>>("head_axis", std::vector<double>{1, 0, 0},
                               "the part's axis in its body frame, pointing to its head (the scene's parts: +x)")
      .check<std::vector<double>>([](const std::vector<double>& v) { return v.size() == 3 && std::hypot(v[0], v[1], v[2]) > 0; },
                                  "needs 3 values, not all 0");
  c.param<double>("slot_radius", 0.012, "m: a part this close to a slot's centre (horizontally) is in it").range(0, 1);
  c.param<double>("max_tilt_deg", 20.0, "degrees from vertical a placed part may lean").range(0, 90);
  c.param<std::vector<std::string>>("ignore", std::vector<std::string>{}, "object ids not counted");
  c.param<std::string>("lane_prefix", "lane_",
                       "scene geoms whose names start with this are the tray's lanes (none: no tray)");
  c.param<double>("lane_radius", 0.02, "m: a part whose centre is this close to a lane's centre lies in it").range(0, 1);
  return c;
}

void PlacementOutcome::start(NodeContext& ctx) {
  world_ = ctx.shared_resource<World>("world");
  const std::string prefix = ctx.params().get<std::string>("slot_prefix");
  const mjModel* m = world_->model();
  slot_geoms_.clear();
  lane_geoms_.clear();
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name && std::string(name).rfind(prefix, 0) == 0) slot_geoms_.push_back(g);
  }
  if (slot_geoms_.empty())
    throw std::invalid_argument("parameter 'slot_prefix': the scene has no geom named '" + prefix + "...'");
  const std::string lanes = ctx.params().get<std::string>("lane_prefix");
  for (int g = 0; g < m->ngeom && !lanes.empty(); ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name && std::string(name).rfind(lanes, 0) == 0) lane_geoms_.push_back(g);
  }
}

void PlacementOutcome::process(NodeContext&) {}

void PlacementOutcome::stop(NodeContext& ctx) {
  if (!world_) return;
  const auto& p = ctx.params();
  const auto axis_v = p.get<std::vector<double>>("head_axis");
  const Eigen::Vector3d head_axis = Eigen::Vector3d(axis_v[0], axis_v[1], axis_v[2]).normalized();
  const double radius = p.get<double>("slot_radius");
  const double cos_tilt = std::cos(p.get<double>("max_tilt_deg") * M_PI / 180);
  const auto ignore = p.get<std::vector<std::string>>("ignore");
  auto d = world_->make_data();
  world_->recorded_state_at(World::kNewest, d.get());
  std::vector<Eigen::Vector3d> slots;
  for (int g : slot_geoms_) slots.emplace_back(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  int parts = 0, placed = 0, head_down = 0;
  std::vector<bool> taken(slots.size(), false), lane_taken(lane_geoms_.size(), false);
  const double lane_radius = p.get<double>("lane_radius");
  std::ostringstream where;
  for (const SimObject& o : world_->objects()) {
    if (std::find(ignore.begin(), ignore.end(), o.id) != ignore.end()) continue;
    ++parts;
    const Eigen::Isometry3d T = world_->body_pose(d.get(), o.body);
    const Eigen::Vector3d centre = T * o.center, axis = T.linear() * head_axis;
    int slot = -1;
    for (std::size_t s = 0; s < slots.size(); ++s)
      if (!taken[s] && std::hypot(centre.x() - slots[s].x(), centre.y() - slots[s].y()) <= radius) slot = int(s);
    const bool upright = std::abs(axis.z()) >= cos_tilt;
    int lane = -1;
    for (std::size_t l = 0; l < lane_geoms_.size() && slot < 0; ++l) {
      const int g = lane_geoms_[l];
      const Eigen::Vector3d c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      if (!lane_taken[l] && std::hypot(centre.x() - c.x(), centre.y() - c.y()) <= lane_radius) lane = int(l);
    }
    const bool flat = std::abs(axis.z()) <= std::sin(std::acos(cos_tilt));
    const bool in_slot = slot >= 0 && upright, in_lane = lane >= 0 && flat;
    const bool is_placed = in_slot || in_lane;
    bool right = in_slot && axis.z() < 0;
    if (in_lane) {
      const int g = lane_geoms_[static_cast<std::size_t>(lane)];
      const Eigen::Vector3d lane_x(d->geom_xmat[9 * g], d->geom_xmat[9 * g + 3], d->geom_xmat[9 * g + 6]);
      right = axis.dot(lane_x) > std::cos(M_PI / 4);
      lane_taken[static_cast<std::size_t>(lane)] = true;
    }
    if (in_slot) taken[static_cast<std::size_t>(slot)] = true;
    placed += is_placed;
    head_down += right;
    const char* state = in_slot ? (right ? "placed, head down" : "placed, head UP")
                        : in_lane ? (right ? "laid in the tray, head right" : "laid in the tray, head WRONG")
                                  : "not placed";
    where << "\n  " << o.id << ": " << state
          << " at (" << std::lround(centre.x() * 1000) << ", " << std::lround(centre.y() * 1000) << ", "
          << std::lround(centre.z() * 1000) << ") mm, axis " << std::lround(std::acos(std::min(1.0, std::abs(axis.z()))) * 180 / M_PI)
          << " deg from vertical";
  }
  ctx.record("parts", parts);
  ctx.record("parts_placed", placed);
  ctx.record("parts_placed_head_down", head_down);
  ctx.record("placement_success", parts > 0 ? double(head_down) / parts : 0.0);
  ctx.log(LogLevel::Info, std::to_string(head_down) + " of " + std::to_string(parts) + " parts placed head down" +
                              (placed > head_down ? " (" + std::to_string(placed - head_down) + " head up)" : "") +
                              where.str());
}

}  // namespace graspflow::sim
