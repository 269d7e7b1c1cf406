#pragma once
// Simulator: one world and any number of ground and aerial robots, advanced together in
// fixed physics steps (ground robots first, so an aerial camera sees where they are now). Robots do not collide with one another
// (the thesis's USARSim runs kept them apart); each sees the walls only. Not thread-safe: one owner thread drives it.
#include "sim/aerial_robot.h"
#include "sim/robot.h"
#include "sim/world.h"

#include <memory>
#include <vector>

namespace cairn::sim {

struct SimulatorOptions {
  double physicsStep = 0.01;  ///< s; sensor times are multiples of it
  uint64_t seed = 1;          ///< robot i's streams derive from (seed, i) unless it sets its own
};

class Simulator {
 public:
  explicit Simulator(World world, SimulatorOptions options = {});
  Simulator(const Simulator &) = delete;
  Simulator &operator=(const Simulator &) = delete;

  /// Adds a robot; options.seed 0 means "derive it from the simulator's seed".
  Robot &addRobot(RobotOptions options);
  /// Takes a robot out of the world (its reference dies); later robots move down one index.
  /// False when it is not this simulator's.
  bool removeRobot(const Robot *robot);
  std::size_t robotCount() const { return robots_.size(); }
  Robot &robot(std::size_t i) { return *robots_[i]; }
  const Robot &robot(std::size_t i) const { return *robots_[i]; }
  const World &world() const { return *world_; }
  World &world() { return *world_; }

  /// Adds a quad-rotor (aerial_robot.h); its seed derives like a ground robot's when 0.
  AerialRobot &addAerialRobot(AerialRobotOptions options);
  bool removeAerialRobot(const AerialRobot *robot);
  std::size_t aerialRobotCount() const { return aerials_.size(); }
  AerialRobot &aerialRobot(std::size_t i) { return *aerials_[i]; }
  const AerialRobot &aerialRobot(std::size_t i) const { return *aerials_[i]; }

  void step();               ///< one physics step for every robot
  void run(double seconds);  ///< whole physics steps covering `seconds`
  double time() const { return time_; }
  const SimulatorOptions &options() const { return options_; }

 private:
  std::unique_ptr<World> world_;  // stable address: robots keep a reference
  SimulatorOptions options_;
  std::vector<std::unique_ptr<Robot>> robots_;
  std::vector<std::unique_ptr<AerialRobot>> aerials_;
  double time_ = 0.0;
  uint64_t steps_ = 0;
  uint64_t added_ = 0;
};

}  // namespace cairn::sim
