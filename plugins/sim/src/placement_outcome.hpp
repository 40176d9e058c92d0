// placement_outcome (see the .cpp): the bin-picking run's result from the physics at its end.
#pragma once

#include <memory>
#include <vector>

#include "graspflow/node.hpp"
#include "world.hpp"

namespace graspflow::sim {

class PlacementOutcome : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;
  void stop(NodeContext& ctx) override;

 private:
  std::shared_ptr<World> world_;
  std::vector<int> slot_geoms_, lane_geoms_;
};

}  // namespace graspflow::sim
