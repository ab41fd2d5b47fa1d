#include "lfc/can/dronecan/transfer.hpp"

#include <algorithm>
#include <cstring>

#include "lfc/can/dronecan/crc.hpp"

namespace lfc::dronecan {

std::size_t encode_message_transfer(std::uint8_t priority, std::uint16_t dtid, std::uint8_t src,
                                    std::uint8_t transfer_id, std::uint64_t signature,
                                    std::span<const std::uint8_t> payload, std::span<can::Frame> out) noexcept {
  if (payload.size() > kMaxPayloadBytes || src == 0 || src > kMaxNodeId || priority > kPriorityLowest) return 0;
  const std::uint32_t id = message_can_id(priority, dtid, src);
  const std::uint8_t tid = static_cast<std::uint8_t>(transfer_id % kTransferIdModulo);
  if (payload.size() <= 7) {
    if (out.empty()) return 0;
    can::Frame& f = out[0];
    f = can::Frame{};
    f.id = id;
    std::copy(payload.begin(), payload.end(), f.data);
    f.data[payload.size()] = make_tail(true, true, false, tid);
    f.len = static_cast<std::uint8_t>(payload.size() + 1);
    return 1;
  }
  Crc16 crc;
  crc.add_signature(signature);
  crc.add(payload);
  const std::size_t total = payload.size() + 2;
  const std::size_t frames = (total + 6) / 7;
  if (frames > out.size()) return 0;
  std::array<std::uint8_t, kMaxPayloadBytes + 2> stream{};
  stream[0] = static_cast<std::uint8_t>(crc.value() & 0xFFU);
  stream[1] = static_cast<std::uint8_t>(crc.value() >> 8);
  std::copy(payload.begin(), payload.end(), stream.begin() + 2);
  bool toggle = false;
  for (std::size_t i = 0; i < frames; ++i) {
    can::Frame& f = out[i];
    f = can::Frame{};
    f.id = id;
    const std::size_t off = i * 7;
    const std::size_t n = std::min<std::size_t>(7, total - off);
    std::memcpy(f.data, stream.data() + off, n);
    f.data[n] = make_tail(i == 0, i + 1 == frames, toggle, tid);
    f.len = static_cast<std::uint8_t>(n + 1);
    toggle = !toggle;
  }
  return frames;
}

std::uint8_t TransferIdCounters::next(std::uint16_t dtid, std::uint8_t dst) noexcept {
  Entry* e = nullptr;
  for (auto& x : entries_) {
    if (x.used && x.dtid == dtid && x.dst == dst) {
      e = &x;
      break;
    }
    if (!x.used) {
      x.used = true;
      x.dtid = dtid;
      x.dst = dst;
      x.tid = 0;
      e = &x;
      break;
    }
  }
  if (e == nullptr) e = &entries_.back();
  const std::uint8_t now = e->tid;
  e->tid = static_cast<std::uint8_t>((e->tid + 1) % kTransferIdModulo);
  return now;
}

const char* to_string(RxStatus s) noexcept {
  switch (s) {
    case RxStatus::consumed: return "consumed";
    case RxStatus::complete: return "complete";
    case RxStatus::not_extended: return "not an extended (29-bit) frame";
    case RxStatus::empty_frame: return "empty frame (no tail byte)";
    case RxStatus::service_frame: return "service frame (not handled)";
    case RxStatus::unknown_type: return "unknown data type ID";
    case RxStatus::missing_start: return "continuation without a start frame";
    case RxStatus::wrong_toggle: return "wrong toggle bit";
    case RxStatus::wrong_transfer_id: return "wrong transfer ID";
    case RxStatus::duplicate: return "duplicate transfer";
    case RxStatus::bad_length: return "non-final frame of a multi-frame transfer is not 8 bytes";
    case RxStatus::crc_mismatch: return "transfer CRC mismatch";
    case RxStatus::oversize: return "transfer longer than its type allows";
    case RxStatus::anonymous_multi: return "multi-frame anonymous transfer";
    case RxStatus::no_slot: return "no free reassembly slot";
    case RxStatus::count_: break;
  }
  return "?";
}

std::uint32_t RxStats::malformed() const noexcept {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < by_status.size(); ++i) {
    const auto s = static_cast<RxStatus>(i);
    if (s == RxStatus::consumed || s == RxStatus::complete || s == RxStatus::not_extended ||
        s == RxStatus::service_frame || s == RxStatus::unknown_type) {
      continue;
    }
    n += by_status[i];
  }
  return n;
}

RxStatus Reassembler::count(RxStatus s) noexcept {
  ++stats_.by_status[static_cast<std::size_t>(s)];
  return s;
}

const TypeInfo* Reassembler::find_type(std::uint16_t dtid) const noexcept {
  for (const auto& t : types_) {
    if (t.dtid == dtid) return &t;
  }
  return nullptr;
}

std::size_t Reassembler::active_slots() const noexcept {
  return static_cast<std::size_t>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.active; }));
}

Reassembler::Slot* Reassembler::find_or_claim(std::uint8_t src, std::uint16_t dtid, bool claim,
                                              std::int64_t now_ns) noexcept {
  for (auto& s : slots_) {
    if (s.used && s.src == src && s.dtid == dtid) return &s;
  }
  if (!claim) return nullptr;
  Slot* pick = nullptr;
  for (auto& s : slots_) {
    if (!s.used || now_ns - s.last_ns > kTransferIdTimeout_ns) {
      pick = &s;
      break;
    }
    if (!s.active && (pick == nullptr || s.last_ns < pick->last_ns)) pick = &s;
  }
  if (pick == nullptr) return nullptr;
  if (pick->used && pick->active) ++stats_.incomplete;
  pick->used = true;
  pick->active = false;
  pick->has_last = false;
  pick->src = src;
  pick->dtid = dtid;
  pick->last_ns = now_ns;
  return pick;
}

RxStatus Reassembler::finish(Slot& s, const TypeInfo& type, std::span<const std::uint8_t> payload) noexcept {
  s.active = false;
  s.has_last = true;
  s.last_tid = s.tid;
  done_.type = &type;
  done_.priority = s.priority;
  done_.src = s.src;
  done_.transfer_id = s.tid;
  done_.stamp_ns = s.start_ns;
  done_.payload = payload;
  return count(RxStatus::complete);
}

RxStatus Reassembler::accept(const can::Frame& frame, std::int64_t now_ns) noexcept {
  if (!frame.extended) return count(RxStatus::not_extended);
  if (frame.len == 0 || frame.len > 8) return count(RxStatus::empty_frame);
  const CanId id = decode_can_id(frame.id);
  if (id.kind == FrameKind::service) return count(RxStatus::service_frame);
  const Tail tail = parse_tail(frame.data[frame.len - 1]);
  const std::size_t n = static_cast<std::size_t>(frame.len - 1);
  const std::span<const std::uint8_t> data(frame.data, n);

  if (id.kind == FrameKind::anonymous) {
    // Anonymous frames carry only the low 2 bits of the DTID; lfc knows no anonymous types.
    if (!(tail.start && tail.end)) return count(RxStatus::anonymous_multi);
    return count(RxStatus::unknown_type);
  }
  const TypeInfo* type = find_type(id.dtid);
  if (type == nullptr) return count(RxStatus::unknown_type);

  Slot* s = find_or_claim(id.src, id.dtid, tail.start, now_ns);
  if (s == nullptr) return count(tail.start ? RxStatus::no_slot : RxStatus::missing_start);
  if (now_ns - s->last_ns > kTransferIdTimeout_ns) {
    // Transfer-ID timeout: forget the transfer in progress and the last transfer ID.
    if (s->active) ++stats_.incomplete;
    s->active = false;
    s->has_last = false;
  }

  if (tail.start) {
    if (tail.toggle) {
      s->last_ns = now_ns;
      return count(RxStatus::wrong_toggle);
    }
    if ((s->active && s->tid == tail.transfer_id) || (!s->active && s->has_last && s->last_tid == tail.transfer_id)) {
      s->last_ns = now_ns;
      return count(RxStatus::duplicate);
    }
    if (s->active) ++stats_.incomplete;
    s->active = false;
    s->tid = tail.transfer_id;
    s->priority = id.priority;
    s->start_ns = now_ns;
    s->last_ns = now_ns;
    if (tail.end) {
      if (n > type->max_payload_bytes) {
        s->has_last = true;
        s->last_tid = s->tid;
        return count(RxStatus::oversize);
      }
      std::copy(data.begin(), data.end(), s->buf.begin());
      s->size = n;
      return finish(*s, *type, std::span<const std::uint8_t>(s->buf.data(), n));
    }
    if (n != 7) return count(RxStatus::bad_length);
    s->crc = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
    std::copy(data.begin() + 2, data.end(), s->buf.begin());
    s->size = n - 2;
    s->active = true;
    s->next_toggle = true;
    return count(RxStatus::consumed);
  }

  // Continuation frame.
  if (!s->active) return count(RxStatus::missing_start);
  if (tail.transfer_id != s->tid) return count(RxStatus::wrong_transfer_id);
  if (tail.toggle != s->next_toggle) return count(RxStatus::wrong_toggle);
  if (!tail.end && n != 7) {
    s->active = false;
    ++stats_.incomplete;
    return count(RxStatus::bad_length);
  }
  const std::size_t limit = std::min(type->max_payload_bytes, kMaxPayloadBytes);
  if (s->size + n > limit) {
    s->active = false;
    ++stats_.incomplete;
    return count(RxStatus::oversize);
  }
  std::copy(data.begin(), data.end(), s->buf.begin() + static_cast<std::ptrdiff_t>(s->size));
  s->size += n;
  s->last_ns = now_ns;
  s->next_toggle = !s->next_toggle;
  if (!tail.end) return count(RxStatus::consumed);
  Crc16 crc;
  crc.add_signature(type->signature);
  crc.add(std::span<const std::uint8_t>(s->buf.data(), s->size));
  if (crc.value() != s->crc) {
    s->active = false;
    return count(RxStatus::crc_mismatch);
  }
  return finish(*s, *type, std::span<const std::uint8_t>(s->buf.data(), s->size));
}

}  // namespace lfc::dronecan
