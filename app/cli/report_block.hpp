#pragma once
// One Markdown report, two commands: `duet-cli judge` owns a block at the top of the model report
// (between two HTML comments), `duet-cli eval` owns the rest and keeps that block when it writes.

#include <filesystem>
#include <string>

namespace duet::cli {

/// The judge's block of a report text, markers included, or "" when it has none.
std::string judge_block(const std::string& text);

/// `text` with its judge block replaced by `block` (markers added), or the block put after the
/// first line when it is a "# " title (else at the top).
std::string with_judge_block(std::string text, const std::string& block);

/// The whole text of a file, or "" when it cannot be read.
std::string read_report(const std::filesystem::path& path);

/// Writes `text` to `path` through a temporary file renamed over it.
void write_report(const std::filesystem::path& path, const std::string& text);

} // namespace duet::cli
