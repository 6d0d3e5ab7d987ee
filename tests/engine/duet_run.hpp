#pragma once
// Runs the duet executable (DUET_EXE, the build's) as a user would, for the tests of its command
// line: with arguments, optionally under `env` settings, and returns its status and what it said.
#include <cstdio>
#include <filesystem>
#include <string>

#include <sys/wait.h>

namespace duet::engine::test {

struct DuetRun {
    int status = -1;
    std::string output; ///< stdout and stderr
};

/// `environment` is put before the command as `env` arguments ("-u DISPLAY FOO=1").
inline DuetRun run_duet(const std::string& arguments, const std::string& environment = {}) {
    const std::string command = (environment.empty() ? "" : "env " + environment + " ") +
                                std::string(DUET_EXE) + " " + arguments + " 2>&1";
    DuetRun run;
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr)
        return run;
    char buffer[4096];
    while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
        run.output.append(buffer, n);
    const int status = pclose(pipe);
    run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

inline std::string quoted(const std::filesystem::path& p) {
    return "'" + p.string() + "'";
}

} // namespace duet::engine::test
