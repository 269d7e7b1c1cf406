#pragma once
// The one definition of what the runtime writes into map_snapshots (issue 15) and how to
// read it back (tests, a replay of the map). Two kinds of row, both the team's map
// (robot_id NULL), in the world frame, metres and radians:
//
//   map_kind "features": feature_count = number of features; features_json = a JSON array
//     of the SLAM map's features, lines first, then planes, then points:
//       {"type": "line",  "id": n, "params": [ρ, α], "covariance": [4, row-major],
//        "endpoints": [ax, ay, bx, by], "observations": n}
//       {"type": "plane", "id": n, "params": [ρ, θ, φ], "covariance": [9, row-major],
//        "boundary": [x0, y0, z0, x1, …] (convex polygon, may be empty), "observations": n}
//       {"type": "point", "id": n, "signature": s (-1: none), "position": [x, y],
//        "covariance": [4, row-major], "observations": n}
//     cells NULL. A value that is not finite is JSON null.
//   map_kind "occupancy_grid": the online occupancy grid (runtime/team_grid.h);
//     feature_count = occupied cells; features_json = its geometry
//       {"cols": c, "rows": r, "cell_width": w, "cell_height": h, "origin": [x, y],
//        "extent": [width, height], "encoding": "qcompress-int8"}
//     (maps/occupancy_grid.h: origin = the outer corner of cell (0, 0), rows grow with y);
//     cells = the c·r cells, row-major from the origin, one signed byte each (-1 unknown,
//     0 free, 1 occupied, as MAPINFO GRIDDATA), compressed as Qt's qCompress does: the
//     uncompressed size as a 4-byte big-endian integer, then a zlib (RFC 1950) stream.
//
// Doubles are written shortest-round-trip, so they read back bit for bit.

#include "maps/occupancy_grid.h"
#include "slam/slam_snapshot.h"
#include "store/report_rows.h"

#include <QString>

#include <optional>

namespace cairn::runtime::map_snapshot {

inline constexpr char kFeaturesKind[] = "features";
inline constexpr char kGridKind[] = "occupancy_grid";

/// The snapshot's lines, planes and points as a "features" row; session and time left 0.
MapSnapshotRow featuresRow(const slam::SlamSnapshot &snapshot);
/// The grid as an "occupancy_grid" row; session and time left 0.
MapSnapshotRow gridRow(const maps::OccupancyGrid &grid);

/// A "features" row's features_json back into lines, planes and points (robots empty);
/// nothing, with the reason in `error`, when it is not that format.
std::optional<slam::SlamSnapshot> featuresOf(const QString &featuresJson, QString *error = nullptr);
/// An "occupancy_grid" row back into the grid; nothing, with the reason, when the geometry
/// or the cells do not fit.
std::optional<maps::OccupancyGrid> gridOf(const QString &featuresJson, const QByteArray &cells, QString *error = nullptr);

}  // namespace cairn::runtime::map_snapshot
