#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>

namespace duet::test {

/// Runs `program` with `arguments` (already shell-quoted), its output going to `log`; returns the
/// exit status, or -1 when it did not exit normally.
inline int run_program(const std::string& program, const std::string& arguments,
                       const std::filesystem::path& log) {
    const std::string command = "'" + program + "' " + arguments + " > '" + log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs the built duet-cli with `arguments`, as run_program().
inline int run_cli(const std::string& arguments, const std::filesystem::path& log) {
    return run_program(DUET_CLI, arguments, log);
}

/// The whole text of a file (empty when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace duet::test
