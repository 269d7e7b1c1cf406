#include "sim/simulator.h"

#include <cmath>

namespace cairn::sim {

Simulator::Simulator(World world, SimulatorOptions options)
    : world_(std::make_unique<World>(std::move(world))), options_(options) {
  if (!(options_.physicsStep > 0.0)) options_.physicsStep = 0.01;
}

Robot &Simulator::addRobot(RobotOptions options) {
  // Counted over every robot ever added, so one added after a removal gets fresh streams.
  ++added_;
  if (options.seed == 0) options.seed = Rng::derive(options_.seed, added_);
  robots_.push_back(std::make_unique<Robot>(*world_, std::move(options)));
  return *robots_.back();
}

bool Simulator::removeRobot(const Robot *robot) {
  for (auto it = robots_.begin(); it != robots_.end(); ++it)
    if (it->get() == robot) {
      for (auto &a : aerials_) a->unwatch(robot);  // no camera may look at a destroyed robot
      robots_.erase(it);
      return true;
    }
  return false;
}

AerialRobot &Simulator::addAerialRobot(AerialRobotOptions options) {
  ++added_;
  if (options.seed == 0) options.seed = Rng::derive(options_.seed, added_);
  aerials_.push_back(std::make_unique<AerialRobot>(std::move(options)));
  return *aerials_.back();
}

bool Simulator::removeAerialRobot(const AerialRobot *robot) {
  for (auto it = aerials_.begin(); it != aerials_.end(); ++it)
    if (it->get() == robot) {
      aerials_.erase(it);
      return true;
    }
  return false;
}

void Simulator::step() {
  for (auto &r : robots_) r->step(options_.physicsStep);
  for (auto &a : aerials_) a->step(options_.physicsStep);
  ++steps_;
  time_ = double(steps_) * options_.physicsStep;  // no accumulated rounding
}

void Simulator::run(double seconds) {
  const auto n = static_cast<long long>(std::llround(seconds / options_.physicsStep));
  for (long long i = 0; i < n; ++i) step();
}

}  // namespace cairn::sim
