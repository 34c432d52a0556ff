// DDS statuses reach C++ handlers as events, on the dispatcher's thread.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "mitori/mesh/mesh.hpp"
#include "support/event_log.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using testing::EventLog;
using testing::shipped_qos;
using testing::test_domain;

// A writer and a reader of one topic in two participants, their status events collected.
template <class T>
struct WatchedPair {
  WatchedPair(const std::string& topic, const std::string& writer_profile = "", const std::string& reader_profile = "")
      : w(a, topic, {writer_profile}), r(b, topic, {reader_profile}) {
    da.on_status(w, writer_events.handler());
    db.on_status(r, reader_events.handler());
    da.start();
    db.start();
  }

  mesh::Participant a{test_domain(), shipped_qos()};
  mesh::Participant b{test_domain(), shipped_qos()};
  mesh::Writer<T> w;
  mesh::Reader<T> r;
  EventLog writer_events;
  EventLog reader_events;
  mesh::Dispatcher da{a};  // after the endpoints: stopped before they go
  mesh::Dispatcher db{b};
};

TEST(StatusEvents, IncompatibleWriterAndReaderRaiseIncompatibleQosOnBothSides) {
  // A best-effort writer cannot serve a reader that asks for reliability.
  WatchedPair<mitori_bench_Payload> p("bench_stream", "sensor_stream", "state_stream");
  EventLog& writer_events = p.writer_events;
  EventLog& reader_events = p.reader_events;
  auto& w = p.w;

  const auto on_writer = writer_events.wait_for<mesh::IncompatibleQosEvent>(5s);
  const auto on_reader = reader_events.wait_for<mesh::IncompatibleQosEvent>(5s);
  ASSERT_TRUE(on_writer.has_value());
  ASSERT_TRUE(on_reader.has_value());
  EXPECT_EQ(on_writer->side, mesh::Side::kWriter);
  EXPECT_EQ(on_reader->side, mesh::Side::kReader);
  EXPECT_EQ(on_reader->policy, "reliability");
  EXPECT_GE(on_reader->total, 1u);
  EXPECT_EQ(w.matched_readers(), 0u);
}

TEST(StatusEvents, SilenceAfterSamplesRaisesDeadlineMissedOnBothSides) {
  WatchedPair<mitori_control_ArmState> p("arm_state");  // control_stream: 4 ms / 6 ms deadline
  EventLog& writer_events = p.writer_events;
  EventLog& reader_events = p.reader_events;
  auto& w = p.w;
  ASSERT_TRUE(w.wait_for_readers(1, 5s));

  mitori_control_ArmState sample{};
  sample.arm_id = 0;
  for (uint64_t i = 1; i <= 3; ++i) {
    sample.stamp.seq = i;
    ASSERT_TRUE(w.write(sample));
  }
  // Then silence: within a few periods both sides report the missed deadline.
  const auto missed_r = reader_events.wait_for<mesh::DeadlineMissedEvent>(2s);
  const auto missed_w = writer_events.wait_for<mesh::DeadlineMissedEvent>(2s);
  ASSERT_TRUE(missed_r.has_value());
  ASSERT_TRUE(missed_w.has_value());
  EXPECT_EQ(missed_r->side, mesh::Side::kReader);
  EXPECT_EQ(missed_w->side, mesh::Side::kWriter);
  EXPECT_GE(missed_r->total, 1u);

  // control_stream liveliness is asserted by writing (manual_by_topic, 20 ms lease): the
  // silent writer is reported as not alive, and the writer learns it lost its liveliness.
  const auto not_alive =
      reader_events.wait_for<mesh::LivelinessChangedEvent>(2s, [](const auto& e) { return e.not_alive_change > 0; });
  ASSERT_TRUE(not_alive.has_value());
  EXPECT_TRUE(writer_events.wait_for<mesh::LivelinessLostEvent>(2s).has_value());
}

TEST(StatusEvents, AFullReaderRejectsSamplesAndSaysWhy) {
  // A reliable keep-all reader that holds at most 2 samples and is never read.
  auto config = qos::QosConfig::load_default();
  config.profiles.apply_overrides_text(R"(
profiles:
  tiny_reader:
    reliability: {kind: reliable, max_blocking_time: 10ms}
    history: keep_all
    resource_limits: {max_samples: 2, max_instances: unlimited, max_samples_per_instance: 2}
)",
                                       "test-overrides.yaml");
  const mesh::Participant a(test_domain(), config);
  const mesh::Participant b(test_domain(), config);
  mesh::Writer<mitori_bench_Payload> w(a, "bench_stream", {"tiny_reader"});
  mesh::Reader<mitori_bench_Payload> r(b, "bench_stream", {"tiny_reader"});
  EventLog reader_events;
  mesh::Dispatcher db(b);
  db.on_status(r, reader_events.handler());
  db.start();
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_bench_Payload sample{};
  for (uint64_t i = 1; i <= 5; ++i) {
    sample.seq = i;
    static_cast<void>(w.write(sample));  // may time out once the reader is full: expected
  }
  const auto rejected = reader_events.wait_for<mesh::SampleRejectedEvent>(5s);
  ASSERT_TRUE(rejected.has_value());
  EXPECT_GE(rejected->total, 1u);
  // Both limits are 2 and every sample is the same instance: either may be the one hit.
  EXPECT_THAT(rejected->reason, ::testing::AnyOf("samples limit", "samples per instance limit"));
}

TEST(StatusEvents, MatchAndWriterDeletionAreReported) {
  const mesh::Participant a(test_domain(), shipped_qos());
  const mesh::Participant b(test_domain(), shipped_qos());
  mesh::Reader<mitori_system_Health> r(b, "health");
  EventLog reader_events;
  mesh::Dispatcher db(b);
  db.on_status(r, reader_events.handler());
  db.start();
  {
    mesh::Writer<mitori_system_Health> w(a, "health");
    const auto matched = reader_events.wait_for<mesh::MatchedEvent>(5s, [](const auto& e) { return e.current == 1; });
    ASSERT_TRUE(matched.has_value());
    EXPECT_EQ(matched->current_change, 1);
    const auto alive =
        reader_events.wait_for<mesh::LivelinessChangedEvent>(5s, [](const auto& e) { return e.alive == 1; });
    ASSERT_TRUE(alive.has_value());
  }
  const auto unmatched = reader_events.wait_for<mesh::MatchedEvent>(
      5s, [](const auto& e) { return e.current == 0 && e.current_change == -1; });
  EXPECT_TRUE(unmatched.has_value());
}

TEST(Dispatcher, RunsDataHandlersOnItsOwnThreadInOrder) {
  const mesh::Participant a(test_domain(), shipped_qos());
  const mesh::Participant b(test_domain(), shipped_qos());
  mesh::Writer<mitori_skill_SubSkillCommand> w(a, "skill_command");
  mesh::Reader<mitori_skill_SubSkillCommand> r(b, "skill_command");
  std::mutex m;
  std::condition_variable cv;
  std::vector<uint64_t> ids;
  std::thread::id handler_thread;
  mesh::Dispatcher db(b);
  db.on_data<mitori_skill_SubSkillCommand>(r, [&](const auto& cmd, const mesh::SampleInfo& info) {
    std::lock_guard lock(m);
    EXPECT_TRUE(info.valid_data);
    ids.push_back(cmd.command_id);
    handler_thread = std::this_thread::get_id();
    cv.notify_all();
  });
  db.start();
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_skill_SubSkillCommand cmd{};
  for (uint64_t id = 1; id <= 50; ++id) {
    cmd.command_id = id;
    ASSERT_TRUE(w.write(cmd));
  }
  std::unique_lock lock(m);
  ASSERT_TRUE(cv.wait_for(lock, 5s, [&] { return ids.size() == 50; })) << ids.size();
  for (uint64_t i = 0; i < 50; ++i) EXPECT_EQ(ids[i], i + 1);
  EXPECT_NE(handler_thread, std::this_thread::get_id());
}

TEST(Dispatcher, AHandlerThatThrowsIsCountedAndDoesNotStopIt) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_skill_SubSkillStatus> w(pp, "skill_status");
  mesh::Reader<mitori_skill_SubSkillStatus> r(pp, "skill_status");
  std::atomic<int> calls{0};
  mesh::Dispatcher d(pp);
  d.on_data<mitori_skill_SubSkillStatus>(r, [&](const auto& s, const auto&) {
    ++calls;
    if (s.command_id == 1) throw std::runtime_error("bad sample");
  });
  d.start();
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_skill_SubSkillStatus s{};
  s.command_id = 1;
  ASSERT_TRUE(w.write(s));
  ASSERT_TRUE(mesh::wait_until([&] { return d.handler_errors() == 1; }, 5s));
  s.command_id = 2;
  ASSERT_TRUE(w.write(s));
  EXPECT_TRUE(mesh::wait_until([&] { return calls == 2; }, 5s));
  EXPECT_EQ(d.last_handler_error(), "bad sample");
}

TEST(Dispatcher, SaysHowLongTheRunningHandlerHasRun) {
  // What the runner holds the systemd watchdog back by: a handler that does not return.
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_skill_SubSkillStatus> w(pp, "skill_status");
  mesh::Reader<mitori_skill_SubSkillStatus> r(pp, "skill_status");
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> entered{0};
  std::atomic<int> returned{0};
  mesh::Dispatcher d(pp);
  d.on_data<mitori_skill_SubSkillStatus>(r, [&](const auto&, const auto&) {
    ++entered;
    released.wait();
    ++returned;
  });
  d.start();
  EXPECT_EQ(d.busy_for(std::chrono::steady_clock::now()), std::chrono::steady_clock::duration::zero());
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  ASSERT_TRUE(w.write(mitori_skill_SubSkillStatus{}));
  ASSERT_TRUE(mesh::wait_until([&] { return entered == 1; }, 5s));
  const auto later = std::chrono::steady_clock::now() + 2s;
  EXPECT_GE(d.busy_for(later), 2s);
  release.set_value();
  ASSERT_TRUE(mesh::wait_until([&] { return returned == 1; }, 5s));
  EXPECT_TRUE(mesh::wait_until(
      [&] { return d.busy_for(std::chrono::steady_clock::now()) == std::chrono::steady_clock::duration::zero(); }, 5s));
}

TEST(Dispatcher, ABatchIsDeliveredWhole) {
  // Three samples arrive in one batch; the first handler call throws, the others still run.
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_skill_SubSkillCommand> w(pp, "skill_command");
  mesh::Reader<mitori_skill_SubSkillCommand> r(pp, "skill_command");
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_skill_SubSkillCommand cmd{};
  for (uint64_t id = 1; id <= 3; ++id) {
    cmd.command_id = id;
    ASSERT_TRUE(w.write(cmd));
  }
  size_t seen = 0;  // all three are in the reader before the dispatcher starts
  ASSERT_TRUE(mesh::wait_until([&] { return (seen += r.read().size()) == 3; }, 5s));
  std::atomic<int> calls{0};
  mesh::Dispatcher d(pp);
  d.on_data<mitori_skill_SubSkillCommand>(r, [&](const auto& c, const auto&) {
    ++calls;
    if (c.command_id == 1) throw std::runtime_error("first");
  });
  d.start();
  EXPECT_TRUE(mesh::wait_until([&] { return calls == 3; }, 5s)) << calls;
  EXPECT_EQ(d.handler_errors(), 1u);
}

TEST(Dispatcher, StopsWhileAReaderIsFlooded) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_bench_Payload> w(pp, "bench_stream", {"state_stream"});
  mesh::Reader<mitori_bench_Payload> r(pp, "bench_stream", {"state_stream"});
  auto d = std::make_unique<mesh::Dispatcher>(pp);
  std::atomic<int> calls{0};
  d->on_data<mitori_bench_Payload>(r, [&](const auto&, const auto&) {
    ++calls;
    std::this_thread::sleep_for(200us);  // slower than the writer
  });
  d->start();
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  std::atomic<bool> flooding{true};
  std::thread writer([&] {
    mitori_bench_Payload p{};
    while (flooding) {
      ++p.seq;
      static_cast<void>(w.write(p));
    }
  });
  ASSERT_TRUE(mesh::wait_until([&] { return calls > 100; }, 5s));
  auto stopped = std::async(std::launch::async, [&] { d->stop(); });
  const bool in_time = stopped.wait_for(5s) == std::future_status::ready;
  flooding = false;
  writer.join();
  EXPECT_TRUE(in_time) << "stop() did not return while data kept arriving";
  stopped.wait();
}

TEST(Reader, ReadWaitsForSamplesNotReadBefore) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_task_TaskModel> w(pp, "task_model");
  mesh::Reader<mitori_task_TaskModel> r(pp, "task_model");
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_task_TaskModel m{};
  idl::copy_bounded(m.task_id, "t");
  ASSERT_TRUE(w.write(m));
  EXPECT_EQ(r.read(5s).size(), 1u);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(r.read(100ms).empty());  // the sample is still there, but already read
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 90ms);
  EXPECT_EQ(r.take().size(), 1u);  // and take still gets it
}

TEST(Reader, TakeLatestIntoCanTakeOneInstance) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Writer<mitori_control_HandState> w(pp, "hand_state");
  mesh::Reader<mitori_control_HandState> r(pp, "hand_state");
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  mitori_control_HandState right{};
  right.hand_id = 0;
  right.stamp.seq = 10;
  mitori_control_HandState left{};
  left.hand_id = 1;
  left.stamp.seq = 20;
  ASSERT_TRUE(w.write(right));
  ASSERT_TRUE(w.write(left));
  size_t seen = 0;
  ASSERT_TRUE(mesh::wait_until([&] { return (seen += r.read().size()) == 2; }, 5s));
  mitori_control_HandState out{};
  mesh::SampleInfo info{};
  ASSERT_TRUE(r.take_latest_into(out, info, &left));
  EXPECT_EQ(out.hand_id, 1u);
  EXPECT_EQ(out.stamp.seq, 20u);
  ASSERT_TRUE(r.take_latest_into(out, info, &right));  // the other hand's state was kept
  EXPECT_EQ(out.stamp.seq, 10u);
  EXPECT_FALSE(r.take_latest_into(out, info));
}

TEST(Reader, TakeWaitsUpToTheTimeoutAndReturnsTheLoan) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  mesh::Reader<mitori_task_TaskModel> r(pp, "task_model");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(r.take(50ms).empty());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 45ms);
  // Many takes in a row: a loan that was not returned would make Cyclone fail here.
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(r.take().empty());
}

TEST(Errors, FailedCallsThrowWithTheCallAndTheDdsText) {
  try {
    const mesh::Participant pp(100000, shipped_qos());
    FAIL() << "domain 100000 must be refused";
  } catch (const mesh::DdsError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("dds_create_participant"));
    EXPECT_LT(e.code(), 0);
  }
}

TEST(Errors, TopicsOutsideTheCatalogueOrOfTheWrongTypeAreRefused) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  EXPECT_THROW(mesh::Writer<mitori_bench_Payload>(pp, "no_such_topic"), mesh::SetupError);
  EXPECT_THROW(mesh::Writer<mitori_bench_Payload>(pp, "depth_frames"), mesh::SetupError);
  EXPECT_THROW(mesh::Reader<mitori_bench_Payload>(pp, "bench_stream", {"no_such_profile"}), qos::ConfigError);
}

}  // namespace
}  // namespace mitori
