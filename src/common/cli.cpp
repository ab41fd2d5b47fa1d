#include "lfc/common/cli.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace lfc::cli {

namespace {

/// The option of `app` (or of a subcommand) whose name starts CLI11's message "NAME: ...".
std::string option_named_in(const CLI::App& app, const std::string& message) {
  std::string best;
  for (const CLI::Option* o : app.get_options()) {
    const std::string name = o->get_name();
    if (message.rfind(name + ":", 0) == 0 && name.size() > best.size()) best = name;
  }
  for (const CLI::App* sub : app.get_subcommands({})) {
    std::string n = option_named_in(*sub, message);
    if (n.size() > best.size()) best = std::move(n);
  }
  return best;
}

}  // namespace

const char* version() noexcept { return LFC_VERSION; }

void configure(CLI::App& app) {
  app.set_version_flag("--version", app.get_name() + " " + LFC_VERSION);
  app.allow_extras();
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

Parsed parse(CLI::App& app, int argc, const char* const* argv) {
  return parse(app, std::vector<std::string>(argv + 1, argv + argc));
}

Parsed parse(CLI::App& app, std::vector<std::string> words) {
  std::reverse(words.begin(), words.end());  // CLI11 takes its words last first
  Parsed p;
  try {
    app.parse(words);
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s\n", e.what());
    p.version = true;
  } catch (const CLI::CallForHelp&) {
    p.help = true;
  } catch (const CLI::CallForAllHelp&) {
    p.help = true;
  } catch (const CLI::ArgumentMismatch& e) {
    // "NAME: 1 required TEXT missing": an option came last without its value(s).
    const std::string name = option_named_in(app, e.what());
    if (name.empty()) {
      p.error = ArgError{ArgError::Kind::kOther, "", e.what()};
    } else {
      p.error = ArgError{ArgError::Kind::kMissingValue, name, e.what()};
    }
  } catch (const CLI::ParseError& e) {
    p.error = ArgError{ArgError::Kind::kOther, "", e.what()};
  }
  return p;
}

std::vector<std::string> unknown(const CLI::App& app) { return app.remaining(true); }

std::optional<std::vector<std::string>> values(const CLI::App& app, const std::string& name, std::size_t n) {
  const CLI::Option* o = app.get_option_no_throw(name);
  if (o == nullptr || o->count() == 0) return std::nullopt;
  const std::vector<std::string>& r = o->results();
  if (r.size() < n) return std::nullopt;
  return std::vector<std::string>(r.end() - static_cast<std::ptrdiff_t>(n), r.end());
}

}  // namespace lfc::cli
