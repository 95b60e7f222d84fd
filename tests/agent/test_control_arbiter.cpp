// ControlArbiter: who may command the robot, on injected clocks (no DDS).
#include <gtest/gtest.h>

#include "clickgo/agent/clock.hpp"
#include "clickgo/service/control_arbiter.hpp"

namespace clickgo::service {
namespace {

using core::CommandRefusal;
using transport::Heartbeat;
using transport::Sender;

class Arbiter : public ::testing::Test {
 protected:
  Arbiter() : steady_(0.0), wall_(5000.0), arbiter_(steady_, wall_, "webot_1") {}

  static Sender who(const char* participant) { return Sender{participant, ""}; }

  /// A heartbeat of `from` stamped on a console clock `offset_s` ahead of the wall clock.
  void heartbeat(const Sender& from, const std::string& name, double offset_s = 0.0) {
    Heartbeat h;
    h.sender_id = name;
    h.seq = ++seq_;
    h.send_stamp_s = wall_.now_s() + offset_s;
    arbiter_.onHeartbeat(from, h);
  }
  /// Advances both clocks, with heartbeats from the live consoles every 0.1 s.
  void run(double s, std::initializer_list<std::pair<Sender, std::string>> live) {
    for (int i = 0; i < static_cast<int>(s / 0.1 + 0.5); ++i) {
      steady_.advance(0.1);
      wall_.advance(0.1);
      for (const auto& [from, name] : live) {
        heartbeat(from, name);
      }
      arbiter_.update();
    }
  }

  agent::ManualClock steady_, wall_;
  ControlArbiter arbiter_;
  std::uint64_t seq_ = 0;
  const Sender a_ = who("aaaaaaaaaaaaaaaaaaaaaaaa");
  const Sender b_ = who("bbbbbbbbbbbbbbbbbbbbbbbb");
};

TEST_F(Arbiter, OneConsoleInControlTheOtherIsRefused) {
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  EXPECT_EQ(arbiter_.controllerLink(), core::LinkState::never);
  EXPECT_EQ(arbiter_.admit(a_, CommandStream::velocity, wall_.now_s(), 1),
            CommandRefusal::not_in_control);
  EXPECT_FALSE(arbiter_.takeControl(a_));
  EXPECT_EQ(arbiter_.controllerName(), "alice");
  EXPECT_EQ(arbiter_.controllerParticipant(), a_.participant);
  EXPECT_EQ(arbiter_.takeControl(b_), CommandRefusal::in_control_elsewhere);
  EXPECT_EQ(arbiter_.admit(b_, CommandStream::goal, wall_.now_s(), 0),
            CommandRefusal::not_in_control);
  EXPECT_FALSE(arbiter_.admit(a_, CommandStream::goal, wall_.now_s(), 0));
  // Releasing frees the robot for the other.
  EXPECT_FALSE(arbiter_.releaseControl(a_));
  EXPECT_TRUE(arbiter_.controllerName().empty());
  EXPECT_FALSE(arbiter_.takeControl(b_));
  EXPECT_EQ(arbiter_.controllerName(), "bob");
}

TEST_F(Arbiter, AConsoleWithoutALiveLinkIsNeverInControl) {
  // Never sent a heartbeat: not tracked, refused.
  EXPECT_EQ(arbiter_.takeControl(a_), CommandRefusal::not_in_control);
  run(0.2, {{a_, "alice"}});
  ASSERT_FALSE(arbiter_.takeControl(a_));
  run(0.5, {});  // silent for 0.5 s: its link is lost
  EXPECT_EQ(arbiter_.controllerLink(), core::LinkState::lost);
  EXPECT_EQ(arbiter_.admit(a_, CommandStream::velocity, wall_.now_s(), 5),
            CommandRefusal::not_in_control);
}

TEST_F(Arbiter, ALostControllerKeepsControlUnlessAnotherTookIt) {
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  ASSERT_FALSE(arbiter_.takeControl(a_));
  run(0.5, {{b_, "bob"}});  // alice falls silent
  EXPECT_EQ(arbiter_.controllerLink(), core::LinkState::lost);
  run(0.2, {{a_, "alice"}, {b_, "bob"}});  // and comes back
  EXPECT_EQ(arbiter_.controllerLink(), core::LinkState::up);
  EXPECT_EQ(arbiter_.controllerName(), "alice");
  run(0.5, {{b_, "bob"}});  // gone again: now bob may take over
  EXPECT_FALSE(arbiter_.takeControl(b_));
  EXPECT_EQ(arbiter_.controllerName(), "bob");
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  EXPECT_EQ(arbiter_.controllerName(), "bob");
  EXPECT_EQ(arbiter_.takeControl(a_), CommandRefusal::in_control_elsewhere);
}

TEST_F(Arbiter, AnotherConsolesWriterLeavingChangesNothingForTheController) {
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  ASSERT_FALSE(arbiter_.takeControl(a_));
  arbiter_.onWriterGone(b_);
  EXPECT_EQ(arbiter_.update(), core::LinkState::up);
  arbiter_.onWriterGone(a_);  // the controller's own writer: lost at once
  EXPECT_EQ(arbiter_.update(), core::LinkState::lost);
  const auto events = arbiter_.takeEvents();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state, core::LinkState::lost);
  EXPECT_EQ(events.back().console, "alice");
}

TEST_F(Arbiter, StampsAndSequencesArePerConsole) {
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  ASSERT_FALSE(arbiter_.takeControl(a_));
  const double now = wall_.now_s();
  EXPECT_FALSE(arbiter_.admit(a_, CommandStream::velocity, now, 10));
  EXPECT_EQ(arbiter_.admit(a_, CommandStream::velocity, now, 10), CommandRefusal::duplicate);
  EXPECT_EQ(arbiter_.admit(a_, CommandStream::velocity, now - 0.6, 11),
            CommandRefusal::stale_command);
  // Far in the future with the largest sequence number: refused, and it poisons nothing.
  EXPECT_EQ(arbiter_.admit(a_, CommandStream::control, now + 1e6, ~0ull),
            CommandRefusal::future_stamp);
  EXPECT_FALSE(arbiter_.admit(a_, CommandStream::control, now + 0.01, 1));
  // bob's commands never touch alice's state.
  EXPECT_EQ(arbiter_.admit(b_, CommandStream::velocity, now + 1e6, ~0ull),
            CommandRefusal::not_in_control);
  EXPECT_FALSE(arbiter_.admit(a_, CommandStream::velocity, now + 0.02, 12));
}

TEST_F(Arbiter, EachConsoleGetsItsOwnEchoAndForgedEchoesCountForNothing) {
  run(0.2, {{a_, "alice"}, {b_, "bob"}});
  ASSERT_FALSE(arbiter_.takeControl(a_));
  auto out = arbiter_.heartbeats();
  ASSERT_EQ(out.size(), 2u);  // one per console
  EXPECT_EQ(out[0].sender_id, "webot_1");
  EXPECT_NE(out[0].echo_seq, out[1].echo_seq);  // each echoes its own console
  // bob answers alice's heartbeat (he reads it on the topic) with a zero round trip and a
  // huge offset: only bob's own estimate could take it, and it does not even match his.
  const Heartbeat& to_alice = out[0];  // consoles in participant order: alice first
  Heartbeat forged;
  forged.sender_id = "alice";
  forged.seq = 999;
  forged.send_stamp_s = wall_.now_s() + 1000.0;
  forged.echo_seq = to_alice.seq;
  forged.echo_send_stamp_s = to_alice.send_stamp_s;
  forged.echo_receive_stamp_s = wall_.now_s() + 1000.0;
  arbiter_.onHeartbeat(b_, forged);
  EXPECT_FALSE(arbiter_.controllerRtt()) << "alice never echoed: no round trip yet";
  // alice's commands still pass on her own clock.
  EXPECT_FALSE(arbiter_.admit(a_, CommandStream::velocity, wall_.now_s(), 1));
}

TEST_F(Arbiter, TheTableOfConsolesIsBounded) {
  for (int i = 0; i < 100; ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "%024d", i);
    heartbeat(who(id), "rogue");
  }
  EXPECT_LE(arbiter_.consoles(), ArbiterConfig{}.max_consoles);
}

}  // namespace
}  // namespace clickgo::service
