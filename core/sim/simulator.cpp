#include "sim/simulator.h"

#include <cmath>

namespace cairn::sim {

Simulator::Simulator(World world, SimulatorOptions options)
    : world_(std::make_unique<World>(std::move(world))), options_(options) {
  if (!(options_.physicsStep > 0.0)) options_.physicsStep = 0.01;
}

Robot &Simulator::addRobot(RobotOptions options) {
  if (options.seed == 0) options.seed = Rng::derive(options_.seed, robots_.size() + 1);
  robots_.push_back(std::make_unique<Robot>(*world_, std::move(options)));
  return *robots_.back();
}

void Simulator::step() {
  for (auto &r : robots_) r->step(options_.physicsStep);
  ++steps_;
  time_ = double(steps_) * options_.physicsStep;  // no accumulated rounding
}

void Simulator::run(double seconds) {
  const auto n = static_cast<long long>(std::llround(seconds / options_.physicsStep));
  for (long long i = 0; i < n; ++i) step();
}

}  // namespace cairn::sim
