#include "lfc/mocap/filter.hpp"

namespace lfc::mocap {

using lfc::config::Section;

MocapConfig config_from_section(const Section& s) {
  MocapConfig c;
  const std::string frame = s.choice("input_frame", "enu", {"enu", "ned"});
  c.input_frame = frame == "ned" ? InputFrame::Ned : InputFrame::Enu;
  const std::string mode = s.choice("stamp_mode", "synced", {"synced", "estimate_offset", "receive_time"});
  c.stamp_mode = mode == "estimate_offset" ? StampMode::EstimateOffset
                 : mode == "receive_time"  ? StampMode::ReceiveTime
                                           : StampMode::Synced;
  c.latency_compensation = s.boolean("latency_compensation", c.latency_compensation);
  config::read_numbers(s, c, MocapConfig::number_keys());
  // The rate band defaults to +-20 % of the nominal rate.
  if (!s.has("rate_min_hz")) c.rate_min_hz = c.rate_nominal_hz * 0.8;
  if (!s.has("rate_max_hz")) c.rate_max_hz = c.rate_nominal_hz * 1.2;
  config::validate_keys(s, [&] { c.validate(); });
  return c;
}

}  // namespace lfc::mocap
