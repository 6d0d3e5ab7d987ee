#include "report_block.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace duet::cli {

namespace {

constexpr std::string_view kBegin = "<!-- judge: begin -->";
constexpr std::string_view kEnd = "<!-- judge: end -->";

/// [start, stop) of the block, stop past its end marker and newline; npos without one.
std::pair<std::size_t, std::size_t> block_span(const std::string& text) {
    const auto b = text.find(kBegin);
    const auto e = b == std::string::npos ? std::string::npos : text.find(kEnd, b);
    if (e == std::string::npos)
        return {std::string::npos, std::string::npos};
    std::size_t stop = e + kEnd.size();
    if (stop < text.size() && text[stop] == '\n')
        ++stop;
    return {b, stop};
}

} // namespace

std::string judge_block(const std::string& text) {
    const auto [b, e] = block_span(text);
    return b == std::string::npos ? std::string() : text.substr(b, e - b);
}

std::string with_judge_block(std::string text, const std::string& block) {
    const std::string wrapped = block.rfind(std::string(kBegin), 0) == 0
                                    ? block
                                    : std::string(kBegin) + "\n" + block + std::string(kEnd) + "\n";
    const auto [b, e] = block_span(text);
    if (b != std::string::npos) {
        text.replace(b, e - b, wrapped);
        return text;
    }
    const auto title_end = text.rfind("# ", 0) == 0 ? text.find('\n') : std::string::npos;
    const std::size_t at = title_end == std::string::npos ? 0 : title_end + 1;
    text.insert(at, "\n" + wrapped);
    return text;
}

std::string read_report(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return {};
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_report(const std::filesystem::path& path, const std::string& text) {
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out)
            throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, path);
}

} // namespace duet::cli
