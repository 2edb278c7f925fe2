// storm's GridNet thread (detector/worker.hpp): tasks in order beside the caller, errors passed on,
// one kept thread when pinned to a core; and the full storm pinned gives the tracks it gives unpinned.
#include <catch2/catch.hpp>

#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "detector/detector.hpp"
#include "detector/worker.hpp"
#include "harness/detector_config.hpp"
#include "harness/frame_from_scan.hpp"
#include "scenarios/builder.hpp"
#include "scenarios/loader.hpp"
#include "sim/simulator.hpp"

using namespace storm;

namespace {

// Unpinned (a thread per task) and pinned (one kept thread): the same contract.
void tasks_in_order(detector::Worker& w, bool kept) {
  std::vector<int> order;
  std::vector<long> tids;  // kernel thread ids (a joined std::thread's id may be reused)
  for (int k = 0; k < 50; ++k) {
    w.post([&, k] {
      tids.push_back(syscall(SYS_gettid));
      order.push_back(k);
    });
  }
  w.wait();
  REQUIRE(order.size() == 50);
  for (int k = 0; k < 50; ++k) CHECK(order[static_cast<size_t>(k)] == k);
  const std::set<long> distinct(tids.begin(), tids.end());
  CHECK(distinct.size() == (kept ? 1u : 50u));
  CHECK(distinct.count(syscall(SYS_gettid)) == 0);  // never the caller's

  w.post([] { throw std::runtime_error("between scans"); });
  CHECK_THROWS_WITH(w.wait(), "between scans");
  CHECK_NOTHROW(w.wait());  // once
  w.post([] { throw std::runtime_error("again"); });
  CHECK_THROWS_WITH(w.post([] {}), "again");  // posting waits for the task before, and its error
  std::atomic<bool> ran{false};
  w.post([&] { ran = true; });
  w.wait();
  CHECK(ran);
}

}  // namespace

TEST_CASE("worker: the tasks run beside the caller, in order, and pass their errors on once", "[worker]") {
  detector::Worker unpinned;
  tasks_in_order(unpinned, false);
  detector::Worker pinned(0);
  tasks_in_order(pinned, true);
}

TEST_CASE("worker: a task in hand is finished before the worker ends", "[worker]") {
  for (const int cpu : {-1, 0}) {
    std::atomic<int> done{0};
    {
      detector::Worker w(cpu);
      w.post([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        done = 1;
      });
    }
    CHECK(done == 1);
  }
}

TEST_CASE("worker: pinned to a core, its tasks run there, and a core the machine lacks is an error", "[worker]") {
  const int last = static_cast<int>(std::thread::hardware_concurrency()) - 1;
  REQUIRE(last >= 0);
  for (const int cpu : {0, last}) {
    detector::Worker w(cpu);
    int where = -2;
    w.post([&] { where = sched_getcpu(); });
    w.wait();
    CHECK(where == cpu);
  }
  CHECK_THROWS_AS(detector::Worker(100000), std::invalid_argument);
}

TEST_CASE("storm with gridnet.cpu: the same tracks as unpinned, and a core out of range names the key", "[worker][storm][gridnet]") {
  auto built = scenarios::build_scenario(
      scenarios::load_scenario(std::string(STORM_SOURCE_DIR) + "/scenarios/ci/human_04_short.yaml"));
  sim::Simulator simulator(built.world, built.rig, built.sim_config);
  const auto pinned_cfg = harness::parse_detector_config("storm:\n  gridnet: {cpu: 0}\n", "c.yaml", "storm");
  CHECK(pinned_cfg.gridnet.cpu == 0);
  auto free = detector::make_detector("storm");
  auto pinned = detector::make_detector("storm", pinned_cfg);
  size_t tracks = 0;
  for (uint64_t k = 0; k < 40; ++k) {
    const auto frame = harness::frame_from_scan(simulator.scan(k));
    const auto a = free->process(frame);
    const auto b = pinned->process(frame);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      CHECK(a[i].id == b[i].id);
      CHECK(a[i].position == b[i].position);  // bit for bit
    }
    tracks += a.size();
  }
  CHECK(tracks > 0);
  CHECK_THROWS_WITH(harness::parse_detector_config("storm:\n  gridnet: {cpu: -2}\n", "c.yaml", "storm"),
                    Catch::Contains("gridnet.cpu"));
  auto cfg = detector::default_config("storm");
  cfg.gridnet.cpu = 4095;
  CHECK_THROWS_WITH(detector::make_detector("storm", cfg), Catch::Contains("gridnet.cpu = 4095: allowed -1 (any core) or 0 .."));
}
