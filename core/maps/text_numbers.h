#pragma once
// Number text shared by the map file formats: shortest round-trip formatting, and strict
// parsing (the whole token must be a finite number) so a typo is an error, not a zero.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cairn::maps::text {

/// Shortest text that reads back as the same double ("50", "0.05", "-12.5").
std::string formatNumber(double value);
/// Leading/trailing blanks allowed; anything else that is not a finite number fails.
std::optional<double> parseNumber(std::string_view token);
std::optional<long long> parseInteger(std::string_view token);
/// "a,b" (blanks allowed) → exactly `count` numbers, or nothing.
std::optional<std::vector<double>> parseNumberList(std::string_view text, char separator, std::size_t count);
std::string_view trimmed(std::string_view s);

}  // namespace cairn::maps::text
