#pragma once
// Paths as plain-text CSV (no Qt, so that core/planning stays Eigen + std only; the JSON form is
// read in core/io into the same PathSpec).
//
// Format, one waypoint a line, in metres in the base frame B:
//     # comment lines start with '#'; blank lines are skipped
//     x_m,y_m,z_m,marker        <- optional header (3 or 4 names as here; "x,y,z" is metres too,
//                                  and "x_mm,y_mm,z_mm" makes the coordinates millimetres)
//     2.0,0,0
//     2.17,0.02,0.01,M1         <- a 4th field names a marker on this waypoint (may be empty)
// Fields are separated by commas and may be padded with spaces; numbers are C-locale decimals. The
// spec read has the default end conditions (leaves the first waypoint along +x, natural end), which
// CSV does not store.

#include <iosfwd>
#include <string>

#include "core/planning/path_spec.h"

namespace cdhm::planning {

/// Reads a path from CSV text. `source` (a file name) prefixes every error's `where`. Throws
/// PathError naming the line and column and the reason for: a wrong number of fields, a field that
/// is not a number, a non-finite number, a repeated marker name, two consecutive lines with the
/// same point, fewer than 2 waypoints.
PathSpec readPathCsv(std::istream& in, const std::string& source = {});
/// Reads a CSV file; throws PathError also when it cannot be opened.
PathSpec readPathCsvFile(const std::string& file);

/// Writes the waypoints and markers (header line, shortest round-trip decimals). Throws PathError
/// for what CSV cannot hold: a marker name with a comma, a quote or a line break, two markers on
/// one waypoint.
void writePathCsv(std::ostream& out, const PathSpec& spec);
/// Writes a CSV file; throws PathError when it cannot be written.
void writePathCsvFile(const std::string& file, const PathSpec& spec);

}  // namespace cdhm::planning
