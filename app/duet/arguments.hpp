#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace duet::app {

/// A command line that does not parse: main prints it with the usage and exits with 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// duet's command line: options with a value and flags. A session file may also be given as the
/// one plain argument (`duet FILE`, as a desktop entry or a file manager starts it): it is taken
/// as --session FILE.
struct Arguments {
    std::map<std::string, std::string> values;
    std::vector<std::string> flags;

    bool has(const std::string& name) const;
    std::optional<std::string> value(const std::string& name) const;
    /// --seconds as a positive number, or 0 when not given; throws UsageError when malformed.
    double seconds() const;

    /// Throws UsageError for an unknown option, a missing value, or a second plain argument.
    static Arguments parse(int argc, char** argv);
};

/// The help text.
extern const char* const usage;

} // namespace duet::app
