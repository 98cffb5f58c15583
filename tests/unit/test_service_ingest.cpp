// The ingest's transport-neutral parts (bounded queue, which loss reports to believe) and,
// over Fast DDS in this process (domain 170), samples and unknown groups becoming events and
// counters.
#include <catch2/catch.hpp>

#include <thread>

#include "domain.hpp"
#include "ingest.hpp"
#include "ingest_queue.hpp"

using namespace fdi;
using fdi::service::Event;
using fdi::service::EventQueue;

namespace {
constexpr std::int64_t ms = 1'000'000;
}

SCENARIO("a deadline miss for a channel heard from within half the deadline is not believed", "[service][ingest]") {
  const std::int64_t deadline = 200 * ms, now = 10'000 * ms;
  GIVEN("a channel heard from 10 ms ago") {
    THEN("a deadline miss is dropped, a lost writer is not") {
      CHECK_FALSE(service::believable_loss(reason::lost_timeout, true, now - 10 * ms, now, deadline));
      CHECK(service::believable_loss(reason::writer_gone, true, now - 10 * ms, now, deadline));
    }
  }
  GIVEN("a channel silent for half the deadline or more, or never heard") {
    THEN("the deadline miss is believed") {
      CHECK(service::believable_loss(reason::lost_timeout, true, now - 100 * ms, now, deadline));
      CHECK(service::believable_loss(reason::lost_timeout, true, now - 150 * ms, now, deadline));
      CHECK(service::believable_loss(reason::lost_timeout, false, 0, now, deadline));
    }
  }
}

SCENARIO("the event queue is bounded: the oldest samples go, counted", "[service][ingest]") {
  GIVEN("a queue of 4") {
    EventQueue q(4);
    WHEN("6 samples arrive before the worker drains") {
      std::vector<Event> got(3);
      for (int i = 0; i < 3; ++i) got[static_cast<std::size_t>(i)].epoch = static_cast<std::uint64_t>(i);
      q.push(got);
      for (int i = 0; i < 3; ++i) got[static_cast<std::size_t>(i)].epoch = static_cast<std::uint64_t>(3 + i);
      q.push(got);
      std::vector<Event> out;
      q.drain(out, std::chrono::milliseconds(0));
      THEN("the newest 4 are kept in order and 2 counted as overrun") {
        REQUIRE(out.size() == 4);
        for (std::size_t i = 0; i < 4; ++i) CHECK(out[i].epoch == 2 + i);
        CHECK(q.overrun() == 2);
      }
    }
    WHEN("nothing arrives") {
      std::vector<Event> out(1);
      const auto t0 = std::chrono::steady_clock::now();
      q.drain(out, std::chrono::milliseconds(30));
      THEN("drain waits, then returns nothing") {
        CHECK(out.empty());
        CHECK(std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(25));
      }
    }
  }
}

TEST_CASE("the ingest turns fdi/sample into events and counts unknown groups (DDS, domain 170)", "[service][ingest][dds]") {
  fdi::dds::Domain domain(170, "fdi-test-ingest");
  fdi::dds::SampleQos q;
  q.deadline_ms = 1000;
  service::Ingest ingest(domain, {"gyro", "accel"}, q);
  auto* writer = domain.make_sample_writer(q);
  fdi::msg::Sample s;
  s.quantity(fdi::msg::ANGULAR_RATE_DEG_S);
  // intra-process: the reader matches the writer of the same participant at once, but wait for it
  for (int i = 0; i < 200; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (int k = 0; k < 3; ++k) {
    s.group_id("accel");
    s.channel_id(1);
    s.epoch(static_cast<std::uint64_t>(k));
    s.value(0.5 + k);
    s.timestamp_ns(1000 + k);
    REQUIRE(writer->write(&s));
  }
  s.group_id("not_ours");
  REQUIRE(writer->write(&s));
  std::vector<Event> events, all;
  for (int i = 0; i < 200 && (all.size() < 3 || ingest.counters().unknown_group < 1); ++i) {
    ingest.drain(events, std::chrono::milliseconds(10));
    all.insert(all.end(), events.begin(), events.end());
  }
  REQUIRE(all.size() == 3);
  for (int k = 0; k < 3; ++k) {
    const Event& e = all[static_cast<std::size_t>(k)];
    CHECK(e.kind == Event::Kind::sample);
    CHECK(e.group == 1);
    CHECK(e.channel == 1);
    CHECK(e.epoch == static_cast<std::uint64_t>(k));
    CHECK(e.value == 0.5 + k);
    CHECK(e.timestamp_ns == 1000 + k);
    CHECK(e.arrival_ns > 0);
  }
  CHECK(ingest.counters().unknown_group == 1);
  CHECK(ingest.counters().last_unknown_group == "not_ours");
  CHECK(ingest.counters().overrun == 0);
}
