// lfc-topic echo: one line per sample.
#include "topic.hpp"

namespace lfc::topic {

int cmd_echo(Context& c, Args& a) {
  const std::string topic = a.pop_front("TOPIC");
  const bool json = a.flag("--json");
  const auto count = static_cast<long>(a.number("--count", 0, 0, 1e12));
  Subscription sub(c, topic, a);
  GenericReader& r = *sub.reader;
  long n = 0;
  while (!g_stop && (count == 0 || n < count)) {
    if (!sub.wait(0.2)) continue;
    while ((count == 0 || n < count) && r.reader.take_untyped(r.sample.get(), r.info)) {
      std::printf("%s\n", r.sample.text(json ? TextStyle::Json : TextStyle::Plain).c_str());
      std::fflush(stdout);
      ++n;
    }
  }
  return n > 0 ? kOk : kFailed;
}

}  // namespace lfc::topic
