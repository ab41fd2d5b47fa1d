// lfc-topic pub: a test pose, or an example sample of any known type (pub --command is command.cpp).
#include "topic.hpp"

namespace lfc::topic {

int pub_pose(Context& c, Args& a, const std::string& topic, const std::vector<std::string>& xyz) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = Args::parse_number("--pose", xyz[static_cast<std::size_t>(i)], -1e4, 1e4);
  const double yaw = a.number("--yaw-deg", 0, -360, 360) * M_PI / 180.0;
  const double rate = a.number("--rate", 100, 0.1, 10000);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const std::string frame = a.text("--frame-id", c.cfg.world_frame_id);
  const auto subs = static_cast<int>(a.number("--wait-subscribers", 0, 0, 100));
  const double timeout = a.number("--timeout", 10, 0.1, 3600);
  a.rest();
  c.start();
  const QosClass qc = qos_for_topic(c, topic, "");
  Writer<geometry_msgs::msg::PoseStampedPubSubType> w(*c.participant, topic, qc);
  if (subs > 0 && !wait_matched(w.status(), subs, timeout)) {
    check_qos(w.status(), topic);
    throw ToolError("fewer than " + std::to_string(subs) + " subscribers on " + topic + " within " + Args::fmt(timeout) + " s");
  }
  geometry_msgs::msg::PoseStamped m;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::int64_t next = lfc::mono_now_ns();
  for (long i = 0; !g_stop && (count == 0 || i < count); ++i) {
    to_msg(p, q, lfc::realtime_now_ns(), frame, m);
    w.write(m);
    next += period_ns;
    sleep_until_ns(next);
  }
  return kOk;
}

int pub_example(Context& c, Args& a, const std::string& topic) {
  const std::string type_arg = a.text("--type", "");
  const TypeInfo* t = find_type_by_ros_name(type_arg);
  if (!t) t = find_type_by_dds_name(type_arg);
  if (!t) throw UsageError("--example needs --type with a known type, got '" + type_arg + "'");
  const auto seed = static_cast<std::uint32_t>(a.number("--seed", 1, 0, 1e6));
  const double rate = a.number("--rate", 10, 0.1, 10000);
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  const auto subs = static_cast<int>(a.number("--wait-subscribers", 0, 0, 100));
  const double timeout = a.number("--timeout", 10, 0.1, 3600);
  const QosClass qc = qos_for_topic(c, topic, a.text("--qos-class", ""));
  a.rest();
  c.start();
  WriterBase w(*c.participant, topic, t->make_type(), qc);
  if (subs > 0 && !wait_matched(w.status(), subs, timeout)) {
    check_qos(w.status(), topic);
    throw ToolError("fewer than " + std::to_string(subs) + " subscribers on " + topic + " within " + Args::fmt(timeout) + " s");
  }
  OwnedSample s(*t);
  t->fill_example(s.get(), seed);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::int64_t next = lfc::mono_now_ns();
  for (long i = 0; !g_stop && (count == 0 || i < count); ++i) {
    check_qos(w.status(), topic);
    w.write_untyped(s.get());
    next += period_ns;
    sleep_until_ns(next);
  }
  // Let a reliable writer deliver before the process goes away.
  if (qc != QosClass::Stream) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return kOk;
}

int cmd_pub(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  if (topic.rfind("rt/", 0) != 0) std::fprintf(stderr, "lfc-topic: note: %s has no rt/ prefix; ROS 2 nodes will not see it\n", topic.c_str());
  if (auto pose = a.option("--pose", 3)) return pub_pose(c, a, topic, *pose);
  if (auto cmd = a.option("--command", 1)) return pub_command(c, a, topic, (*cmd)[0]);
  if (auto cmd = a.option("--fleet-command", 1)) return pub_fleet_command(c, a, topic, (*cmd)[0]);
  if (a.flag("--example")) return pub_example(c, a, topic);
  throw UsageError("pub needs --pose X Y Z, --command KIND, --fleet-command KIND or --type T --example");
}

}  // namespace lfc::topic
