// The entry point of Duet's command-line programs. duet-cli holds the offline tools (`duet-cli
// --help` lists them); duet-train, built only with LibTorch, holds the one command `train`, which
// it runs directly (`duet-train --help`).
#include "command.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

namespace duet::cli {

namespace {
std::vector<Command>& registry() {
    static std::vector<Command> all;
    return all;
}
} // namespace

Registration::Registration(Command command) {
    auto& all = registry();
    all.push_back(std::move(command));
    std::sort(all.begin(), all.end(),
              [](const Command& a, const Command& b) { return a.name < b.name; });
}

std::span<const Command> commands() {
    return registry();
}

} // namespace duet::cli

namespace {

void print_usage(const char* program) {
    std::printf("usage: %s COMMAND [ARGS...]\n       %s COMMAND --help\n\ncommands:\n", program,
                program);
    for (const auto& c : duet::cli::commands())
        std::printf("  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                    static_cast<int>(c.summary.size()), c.summary.data());
}

/// Runs `command` on the arguments from argv[first]; an error is printed after `who`.
int run(const duet::cli::Command& command, const std::string& who, int argc, char** argv,
        int first) {
    try {
        return command.run(
            std::span<char* const>(argv + first, static_cast<std::size_t>(argc - first)));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", who.c_str(), e.what());
        return 1;
    }
}

} // namespace

int main(int argc, char** argv) {
    const std::string_view invoked = argc > 0 ? argv[0] : "duet-cli";
    const auto slash = invoked.find_last_of('/');
    const std::string program(slash == std::string_view::npos ? invoked
                                                              : invoked.substr(slash + 1));
    const auto all = duet::cli::commands();
    // A program of one command takes that command's arguments directly.
    if (all.size() == 1)
        return run(all.front(), program, argc, argv, 1);

    if (argc < 2 || std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
        print_usage(program.c_str());
        return argc < 2 ? 2 : 0;
    }
    const std::string_view name = argv[1];
    for (const auto& c : all)
        if (c.name == name)
            return run(c, program + " " + std::string(name), argc, argv, 2);
    std::fprintf(stderr, "%s: unknown command '%s'\n\n", program.c_str(), argv[1]);
    print_usage(program.c_str());
    return 2;
}
