#include "fuzz_decoder.hpp"

#include <string_view>

#include "lfc/can/dronecan/candump.hpp"
#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/dronecan/transfer.hpp"

namespace lfc::dronecan {
namespace {

template <typename Msg>
void decode_and_reencode(std::span<const std::uint8_t> payload) noexcept {
  Msg m;
  if (!decode(payload, m)) return;
  std::array<std::uint8_t, Msg::kMaxBytes> buf{};
  (void)encode(m, buf);
}

void decode_any(const RxTransfer& t) noexcept {
  switch (t.type->dtid) {
    case NodeStatus::kDtid: decode_and_reencode<NodeStatus>(t.payload); break;
    case RawCommand::kDtid: decode_and_reencode<RawCommand>(t.payload); break;
    case EscStatus::kDtid: decode_and_reencode<EscStatus>(t.payload); break;
    case AhrsSolution::kDtid: decode_and_reencode<AhrsSolution>(t.payload); break;
    case AttitudeSetpoint::kDtid: decode_and_reencode<AttitudeSetpoint>(t.payload); break;
    default: break;
  }
}

}  // namespace

int fuzz_decoder_one_input(const std::uint8_t* data, std::size_t size) noexcept {
  // 1. The input as candump text.
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    can::Frame f;
    if (parse_frame_line(text.substr(pos, nl - pos), f) == nullptr) {
      std::array<char, 32> out{};
      (void)format_frame(f, out);
    }
    pos = nl + 1;
  }
  // 2. The input as binary frames into the reassembler. Known DTIDs are made likely by
  //    taking the type from a table when the flags byte says so.
  Reassembler rx(kKnownTypes);
  std::int64_t now_ns = 0;
  std::size_t i = 0;
  while (i + 5 <= size) {
    can::Frame f;
    std::uint32_t id = static_cast<std::uint32_t>(data[i]) | (static_cast<std::uint32_t>(data[i + 1]) << 8) |
                       (static_cast<std::uint32_t>(data[i + 2]) << 16) | (static_cast<std::uint32_t>(data[i + 3]) << 24);
    const std::uint8_t flags = data[i + 4];
    i += 5;
    if ((flags & 0x80U) != 0) {
      const TypeInfo& t = kKnownTypes[(id >> 24) % kKnownTypes.size()];
      id = message_can_id(static_cast<std::uint8_t>(id & 0x1FU), t.dtid, static_cast<std::uint8_t>((id >> 8) & 0x7FU));
    }
    f.extended = (flags & 0x40U) == 0;
    f.id = id & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.len = static_cast<std::uint8_t>(flags & 0x0FU);  // may claim up to 15: the decoder must cope
    const std::size_t n = f.len > 8 ? 8 : f.len;
    for (std::size_t k = 0; k < n && i < size; ++k) f.data[k] = data[i++];
    if (i + 2 <= size) {
      now_ns += static_cast<std::int64_t>(data[i] | (data[i + 1] << 8)) * 100'000;  // up to 6.5 s steps
      i += 2;
    }
    if (rx.accept(f, now_ns) == RxStatus::complete) decode_any(rx.transfer());
  }
  // 3. The input as a payload of every type.
  const std::span<const std::uint8_t> whole(data, size);
  decode_and_reencode<NodeStatus>(whole);
  decode_and_reencode<RawCommand>(whole);
  decode_and_reencode<EscStatus>(whole);
  decode_and_reencode<AhrsSolution>(whole);
  decode_and_reencode<AttitudeSetpoint>(whole);
  return 0;
}

}  // namespace lfc::dronecan
