// Simulator speed (issue 5): simulated seconds per wall second, 4 robots in the office
// world with every sensor on (laser 361 beams at 5 Hz, depth camera, rings, …). Target ≥ 50×.
#include "sim/simulator.h"

#include <benchmark/benchmark.h>

namespace {
void BM_FourRobotsAllSensors(benchmark::State &state) {
  auto world = cairn::sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
  if (!world) {
    state.SkipWithError(world.error().c_str());
    return;
  }
  cairn::sim::Simulator sim(std::move(world).value());
  for (int i = 0; i < 4; ++i) {
    cairn::sim::RobotOptions o;
    o.start = {3.0 + 4.0 * i, 6.0, 0.0};
    o.sensors.gps.enabled = true;
    o.sensors.depthCamera.enabled = true;
    sim.addRobot(o).setVelocity(0.2, 0.05);
  }
  const double simulated = 10.0;
  for (auto _ : state) {
    sim.run(simulated);
    for (std::size_t i = 0; i < sim.robotCount(); ++i) benchmark::DoNotOptimize(sim.robot(i).takeReadings());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FourRobotsAllSensors)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
