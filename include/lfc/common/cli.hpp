#pragma once
// lfc::cli: every program's command line goes through CLI11; this is the little each of them
// shares. configure() sets an App up the way lfc's programs have always read their arguments (a
// repeated option takes its last value; an argument no option or positional takes is kept, not
// thrown, so that the program words the error as it always has); parse() runs CLI11 and turns
// its outcome into help / error / fine without letting a CLI11 exception out.
//
// Each program keeps its own usage text (printed for -h / --help) and its own error wording and
// exit status; parse() only says what went wrong and with which argument.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lfc::cli {

/// What is wrong with a command line.
struct ArgError {
  enum class Kind {
    kMissingValue,  ///< `argument` (an option) came last, short of its value(s)
    kOther,         ///< anything else CLI11 refused; `message` is its text
  };
  Kind kind = Kind::kOther;
  std::string argument;
  std::string message;
};

struct Parsed {
  bool help = false;              ///< -h / --help was given: print the usage, exit 0
  bool version = false;           ///< --version was given and printed ("NAME VERSION"): exit 0
  std::optional<ArgError> error;  ///< the command line is wrong
};

/// Call before adding options: last value wins, unknown arguments are kept (see unknown()),
/// --version prints "NAME VERSION" (lfc's version) and parse() says so.
/// Subcommands added afterwards inherit both.
void configure(CLI::App& app);

/// lfc's version (the project's, from CMake).
const char* version() noexcept;

/// Parses argv[1..argc). Never throws a CLI11 error.
Parsed parse(CLI::App& app, int argc, const char* const* argv);
/// Parses words already split (first word first), e.g. one line of a command session.
Parsed parse(CLI::App& app, std::vector<std::string> words);

/// The arguments no option or positional took: `app`'s (in command-line order), then those of
/// the subcommands that ran.
std::vector<std::string> unknown(const CLI::App& app);

/// The values an option was given (its last occurrence's `n`), or nullopt when it was not given.
std::optional<std::vector<std::string>> values(const CLI::App& app, const std::string& name, std::size_t n);

}  // namespace lfc::cli
