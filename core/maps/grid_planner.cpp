#include "maps/grid_planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

namespace cairn::maps {

namespace {

constexpr uint8_t kBlocked = 1;
constexpr uint8_t kGoal = 2;
// The search state of a cell lives in its flags (rebuilt for every plan, 1 byte per cell,
// mostly in cache): a neighbour's test reads no g of a closed or unreached cell — on
// million-cell grids such reads of a 16-byte node were the hottest cache misses. g and
// parent are valid where kReached is set; a cell is closed (expanded) where kClosed is set.
constexpr uint8_t kReached = 4;
constexpr uint8_t kClosed = 8;
constexpr uint32_t kNoParent = std::numeric_limits<uint32_t>::max();
// The open list orders by one 64-bit key: f in 2^-20 cells (about 1e-6) in the upper 40
// bits, the tie key scaled to 24 bits below it, so a comparison is one integer compare.
// f up to 2^20 cells (a million; larger f saturate and lose their order). Distinct path
// costs a + b√2 on grids up to thousands of cells differ by far more than 2^-20.
constexpr int kFractionBits = 20;
constexpr int kTieBits = 24;
constexpr uint64_t kTieMax = (uint64_t(1) << kTieBits) - 1;
constexpr uint64_t kFMax = (uint64_t(1) << (64 - kTieBits)) - 1;
// Buckets of 1/16 cell: f-values are sums of 1, √2 and h, so a bucket holds few distinct
// f and its heap stays small; wider ones let the heap grow to ~40k entries on the office.
constexpr int kBucketShift = kTieBits + kFractionBits - 4;
// The buckets are a ring of kRing (16 cells of f), reused round and round, so the few
// that take pushes stay in cache: a push lands at most max step cost + max |Δh| per step
// (< 5 cells) above the current bucket. Farther pushes (jump point search's long jumps)
// wait in far_ until the ring reaches them.
constexpr std::size_t kRing = 256;

// A step on the padded grid: offsets are plain index differences, the border is blocked.
struct Move {
  int32_t offset;
  int8_t dx, dy, dz;
  uint8_t cornerCount;
  std::array<int32_t, 6> corners;  // index offsets that must be free (no corner cutting)
  double cost;
};

std::vector<Move> movesFor(bool is3D, int32_t sx, int32_t sxy) {
  const int zRange = is3D ? 1 : 0;
  std::vector<Move> moves;
  for (int dz = -zRange; dz <= zRange; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        if (axes == 0) continue;
        Move m{};
        m.offset = dx + dy * sx + dz * sxy;
        m.dx = static_cast<int8_t>(dx);
        m.dy = static_cast<int8_t>(dy);
        m.dz = static_cast<int8_t>(dz);
        m.cost = std::sqrt(static_cast<double>(axes));
        // Every proper sub-move (drop some of the non-zero components) passes a corner.
        for (int mask = 1; mask < 7; ++mask) {
          const int sdx = (mask & 1) ? dx : 0, sdy = (mask & 2) ? dy : 0, sdz = (mask & 4) ? dz : 0;
          const int subAxes = (sdx != 0) + (sdy != 0) + (sdz != 0);
          if (subAxes == 0 || subAxes == axes) continue;
          const int32_t off = sdx + sdy * sx + sdz * sxy;
          if (std::find(m.corners.begin(), m.corners.begin() + m.cornerCount, off) == m.corners.begin() + m.cornerCount)
            m.corners[m.cornerCount++] = off;
        }
        moves.push_back(m);
      }
  return moves;
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on chained string operator+.
std::string cellText(GridCell c, bool is3D) {
  std::string s("(");
  s.append(std::to_string(c.x)).append(", ").append(std::to_string(c.y));
  if (is3D) s.append(", ").append(std::to_string(c.z));
  s.append(")");
  return s;
}

// The unit step (an index offset on the padded grid, rows of px) from cell a towards b on
// the same row, column or diagonal.
int32_t lineStep(uint32_t a, uint32_t b, int32_t px) {
  const int32_t ax = static_cast<int32_t>(a % static_cast<uint32_t>(px)),
                ay = static_cast<int32_t>(a / static_cast<uint32_t>(px));
  const int32_t bx = static_cast<int32_t>(b % static_cast<uint32_t>(px)),
                by = static_cast<int32_t>(b / static_cast<uint32_t>(px));
  return (bx > ax) - (bx < ax) + ((by > ay) - (by < ay)) * px;
}

// The heuristic's distance for the per-axis |Δ| (cells), chosen at compile time.
template <Heuristic H>
double distanceFor(double ax, double ay, double az) {
  constexpr double kSqrt2m1 = 0.41421356237309504880, kSqrt3mSqrt2 = 0.31783724519578224;
  if constexpr (H == Heuristic::Manhattan) {
    return ax + ay + az;
  } else if constexpr (H == Heuristic::Chebyshev) {
    return std::max({ax, ay, az});
  } else if constexpr (H == Heuristic::Octile) {
    // Sorted |Δ| a ≥ b ≥ c: c √3-steps, b − c √2-steps, a − b straight steps.
    double a = ax, b = ay, c = az;
    if (a < b) std::swap(a, b);
    if (b < c) std::swap(b, c);
    if (a < b) std::swap(a, b);
    return a + kSqrt2m1 * b + kSqrt3mSqrt2 * c;
  } else {
    return std::sqrt(ax * ax + ay * ay + az * az);
  }
}
// The same in 2D (Δz = 0), without the third axis.
template <Heuristic H>
double distanceFor(double ax, double ay) {
  if constexpr (H == Heuristic::Manhattan) {
    return ax + ay;
  } else if constexpr (H == Heuristic::Chebyshev) {
    return std::max(ax, ay);
  } else if constexpr (H == Heuristic::Octile) {
    return std::max(ax, ay) + 0.41421356237309504880 * std::min(ax, ay);
  } else {
    return std::sqrt(ax * ax + ay * ay);
  }
}

}  // namespace

// The current bucket's heap: 4-ary (half the levels of a binary heap, and the four
// children share a cache line), a min-heap on the key (f, then tie).
namespace {
inline bool before(const auto &a, const auto &b) { return a.key < b.key; }

template <typename Entry>
void siftUp(std::vector<Entry> &heap, std::size_t i) {
  const Entry e = heap[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!before(e, heap[parent])) break;
    heap[i] = heap[parent];
    i = parent;
  }
  heap[i] = e;
}

template <typename Entry>
void siftDown(std::vector<Entry> &heap, std::size_t i) {
  const std::size_t n = heap.size();
  const Entry e = heap[i];
  for (;;) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) break;
    std::size_t best = first;
    if (first + 4 <= n) {
      // All four children: pick the least without branches.
      const std::size_t a = before(heap[first + 1], heap[first]) ? first + 1 : first;
      const std::size_t b = before(heap[first + 3], heap[first + 2]) ? first + 3 : first + 2;
      best = before(heap[b], heap[a]) ? b : a;
    } else {
      for (std::size_t c = first + 1; c < n; ++c)
        if (before(heap[c], heap[best])) best = c;
    }
    if (!before(heap[best], e)) break;
    heap[i] = heap[best];
    i = best;
  }
  heap[i] = e;
}
}  // namespace

// Field by field: push_back(const &) read the entry, just stored in pieces on the stack,
// back as one 16-byte load, which stalls on store forwarding. Compilers without C++20's
// parenthesised aggregate init (clang 14, the fuzz build) take the braced temporary.
#if defined(__cpp_aggregate_paren_init)
#define CAIRN_PUSH_OPEN(vec, e) (vec).emplace_back((e).key, (e).index, (e).parent)
#else
#define CAIRN_PUSH_OPEN(vec, e) (vec).push_back(OpenEntry{(e).key, (e).index, (e).parent})
#endif

// Inlined: it runs for every cell reached or improved.
[[gnu::always_inline]] inline void GridPlanner::pushOpen(OpenEntry e) {
  const std::size_t b = static_cast<std::size_t>(e.key >> kBucketShift);
  if (b > currentBucket_) {
    if (b - currentBucket_ < kRing) {
      CAIRN_PUSH_OPEN(buckets_[b % kRing], e);
      ++bucketed_;
    } else {
      CAIRN_PUSH_OPEN(far_, e);
      farMin_ = std::min(farMin_, b);
    }
    return;
  }
  // Into the current bucket (or below it, which an inconsistent heuristic can do). Below
  // its minimum — A* with the lowest-h rule stepping along a plateau of equal f does this
  // all the time — the small front heap, all of it served first.
  const bool hasSorted = sortedNext_ < sorted_.size();
  const bool belowMinimum = (hasSorted || !heap_.empty()) && (!hasSorted || before(e, sorted_[sortedNext_])) &&
                            (heap_.empty() || before(e, heap_.front()));
  std::vector<OpenEntry> &target = belowMinimum ? front_ : heap_;
  CAIRN_PUSH_OPEN(target, e);
  siftUp(target, target.size() - 1);
}
#undef CAIRN_PUSH_OPEN

// Jump point search (Harabor & Grastien 2011), in the variant without corner cutting
// (a diagonal step needs both orthogonal neighbours free, as in plain A*). Then:
// - a diagonal step has no forced neighbours: any cell it would prune is reached at
//   most as cheaply by a path that went straight first;
// - a straight step along x into c has a forced neighbour on side s when the cell
//   behind c on that side (c − dx + s) is blocked: the diagonal from the parent to
//   c + s is then not allowed, so c + s and c + dx + s must be reached through c;
// - a diagonal jump stops where one of its two straight sub-jumps finds a jump point.
// Goals are jump points. Successors are the jump points found from a cell along its
// unpruned directions, with g + the line's length; the padded border stops every jump.
// Returns the padded index of the goal reached, or −1.
template <typename Priority>
int64_t GridPlanner::jumpPointSearch(uint32_t startIndex, int32_t px, std::size_t &expanded, Priority priority) {
  uint8_t *flags = flags_.data();
  double *g = g_.data();
  uint32_t *parents = parent_.data();
  constexpr double kSqrt2 = 1.41421356237309504880;
  auto isFree = [flags](uint32_t i) { return (flags[i] & kBlocked) == 0; };
  auto at = [](uint32_t i, int32_t offset) { return static_cast<uint32_t>(static_cast<int32_t>(i) + offset); };
  constexpr uint32_t kNone = kNoParent;
  // Straight jump from c (free) along step; side is the perpendicular unit offset.
  auto jumpStraight = [&](uint32_t c, int32_t step, int32_t side) -> uint32_t {
    for (;;) {
      if (flags[c] & kGoal) return c;
      const uint32_t back = at(c, -step);
      if ((isFree(at(c, side)) && !isFree(at(back, side))) || (isFree(at(c, -side)) && !isFree(at(back, -side)))) return c;
      const uint32_t n = at(c, step);
      if (!isFree(n)) return kNone;
      c = n;
    }
  };
  // Diagonal jump from c (free, entered legally) along stepX + stepY.
  auto jumpDiagonal = [&](uint32_t c, int32_t stepX, int32_t stepY) -> uint32_t {
    for (;;) {
      if (flags[c] & kGoal) return c;
      const uint32_t nx = at(c, stepX), ny = at(c, stepY);
      const bool freeX = isFree(nx), freeY = isFree(ny);
      if (freeX && jumpStraight(nx, stepX, stepY > 0 ? px : -px) != kNone) return c;
      if (freeY && jumpStraight(ny, stepY, stepX) != kNone) return c;
      const uint32_t n = at(c, stepX + stepY);
      if (!freeX || !freeY || !isFree(n)) return kNone;
      c = n;
    }
  };

  // plan() has reached the start and pushed it.
  (void)startIndex;
  OpenEntry top{};
  struct Dir {
    int8_t dx, dy;
  };
  std::array<Dir, 8> dirs{};
  while (popOpen(top)) {
    const uint32_t cur = top.index;
    if ((flags[cur] & kClosed) || parents[cur] != top.parent) continue;  // superseded
    flags[cur] |= kClosed;
    ++expanded;
    if (flags[cur] & kGoal) return cur;
    std::size_t count = 0;
    const uint32_t curParent = parents[cur];
    if (curParent == kNoParent) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx != 0 || dy != 0) dirs[count++] = {static_cast<int8_t>(dx), static_cast<int8_t>(dy)};
    } else {
      const int32_t back = lineStep(cur, curParent, px);   // towards the parent
      const int32_t bx = ((back % px) + px + 1) % px - 1;  // −1, 0, 1
      const int dx = -bx, dy = -((back - bx) / px);
      if (dx != 0 && dy != 0) {
        dirs[count++] = {static_cast<int8_t>(dx), 0};
        dirs[count++] = {0, static_cast<int8_t>(dy)};
        dirs[count++] = {static_cast<int8_t>(dx), static_cast<int8_t>(dy)};
      } else {
        dirs[count++] = {static_cast<int8_t>(dx), static_cast<int8_t>(dy)};
        const int32_t step = dx + dy * px;
        for (int s = -1; s <= 1; s += 2) {
          // The perpendicular side s: (0, s) for a step along x, (s, 0) along y.
          const int sx = dx != 0 ? 0 : s, sy = dx != 0 ? s : 0;
          if (isFree(at(cur, -step + sx + sy * px))) continue;  // not forced
          dirs[count++] = {static_cast<int8_t>(sx), static_cast<int8_t>(sy)};
          dirs[count++] = {static_cast<int8_t>(dx + sx), static_cast<int8_t>(dy + sy)};
        }
      }
    }
    const double gCur = g[cur];
    for (std::size_t k = 0; k < count; ++k) {
      const int32_t ox = dirs[k].dx, oy = dirs[k].dy * px;
      const uint32_t first = at(cur, ox + oy);
      if (!isFree(first)) continue;
      uint32_t jp = kNone;
      if (ox != 0 && oy != 0) {
        if (!isFree(at(cur, ox)) || !isFree(at(cur, oy))) continue;  // no corner cutting
        jp = jumpDiagonal(first, ox, oy);
      } else {
        jp = jumpStraight(first, ox + oy, ox != 0 ? px : 1);
      }
      if (jp == kNone) continue;
      const uint8_t jpFlags = flags[jp];
      if (jpFlags & kClosed) continue;
      const int32_t ddx =
          std::abs(static_cast<int32_t>(jp % static_cast<uint32_t>(px)) - static_cast<int32_t>(cur % static_cast<uint32_t>(px)));
      const int32_t ddy =
          std::abs(static_cast<int32_t>(jp / static_cast<uint32_t>(px)) - static_cast<int32_t>(cur / static_cast<uint32_t>(px)));
      const double gNext = gCur + (ox != 0 && oy != 0 ? kSqrt2 * ddx : static_cast<double>(ddx + ddy));
      if ((jpFlags & kReached) && gNext >= g[jp]) continue;
      g[jp] = gNext;
      parents[jp] = cur;
      flags[jp] = jpFlags | kReached;
      pushOpen({priority(jp, gNext), jp, cur});
    }
  }
  return -1;
}

GridPlanner::GridPlanner(GridPlannerOptions options) : options_(options) {}

const char *toString(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::AStar: return "astar";
    case SearchAlgorithm::Dijkstra: return "dijkstra";
    case SearchAlgorithm::GreedyBestFirst: return "greedy";
    case SearchAlgorithm::JumpPointSearch: return "jps";
  }
  return "astar";
}
const char *toString(Heuristic h) {
  switch (h) {
    case Heuristic::Manhattan: return "manhattan";
    case Heuristic::Chebyshev: return "chebyshev";
    case Heuristic::Euclidean: return "euclidean";
    case Heuristic::Octile: return "octile";
  }
  return "euclidean";
}
const char *toString(TieBreak t) { return t == TieBreak::LowestH ? "lowest-h" : "cross-product"; }
bool isAdmissible(Heuristic h) { return h != Heuristic::Manhattan; }

namespace {

// Why the request cannot be planned (empty if it can): start and goals on the grid and free.
std::string requestError(const PlanningGrid &grid, GridCell start, const std::vector<GridCell> &goals) {
  const bool is3D = grid.is3D();
  if (grid.empty()) return "planning: the grid is empty";
  if (grid.cellCount() >= std::numeric_limits<uint32_t>::max()) return "planning: the grid is too large";
  if (!grid.contains(start)) return "start " + cellText(start, is3D) + " lies outside the grid";
  if (grid.isBlocked(start))
    return "start " + cellText(start, is3D) + " lies in an obstacle (or within the robot's radius of one)";
  if (goals.empty()) return "planning: no goal given";
  for (std::size_t i = 0; i < goals.size(); ++i) {
    std::string name("goal ");
    if (goals.size() > 1) name.append(std::to_string(i + 1)).append(" ");
    if (!grid.contains(goals[i])) return name + cellText(goals[i], is3D) + " lies outside the grid";
    if (grid.isBlocked(goals[i]))
      return name + cellText(goals[i], is3D) + " lies in an obstacle (or within the robot's radius of one)";
  }
  return {};
}

// The open list's key of a cell. f = wg·g + wh·h: weights 1 and 0 give g + h (A*, JPS),
// g (Dijkstra) or h (greedy) bit for bit, without a branch per push. f as an integer:
// sums of √2 that are equal on paper tie despite rounding, and the tie key then decides.
// (A cast, not std::round: that is a library call, and f ≥ 0.)
struct PriorityKey {
  double wg, wh;
  double tieScale;  ///< maps the tie key's largest value (h, or the cross product) to kTieMax
  uint64_t operator()(double g, double h, double tie) const {
    const double f = wg * g + wh * h;
    const uint64_t fq = std::min(static_cast<uint64_t>(f * (1 << kFractionBits) + 0.5), kFMax);
    const uint64_t tq = std::min(static_cast<uint64_t>(tie * tieScale + 0.5), kTieMax);
    return (fq << kTieBits) | tq;
  }
};

// h of a cell (the least distance to a goal) and its tie key, per heuristic, tie rule and
// 2D/3D; Dijkstra ignores h in f but still breaks ties with it.
template <Heuristic H, bool Cross, bool Flat>
struct Estimate {
  const std::vector<GridCell> &goals;
  GridCell start;
  static double distanceTo(const GridCell &goal, int x, int y, int z) {
    if constexpr (Flat) {
      (void)z;
      return distanceFor<H>(std::abs(x - goal.x), std::abs(y - goal.y));
    } else {
      return distanceFor<H>(std::abs(x - goal.x), std::abs(y - goal.y), std::abs(z - goal.z));
    }
  }
  double operator()(int x, int y, int z, double &tie) const {
    double best = std::numeric_limits<double>::infinity();
    const GridCell *nearest = &goals.front();
    for (const GridCell &goal : goals) {
      const double d = distanceTo(goal, x, y, z);
      if (d < best) {
        best = d;
        nearest = &goal;
      }
    }
    if constexpr (Cross) {
      const double ux = x - nearest->x, uy = y - nearest->y, uz = z - nearest->z;
      const double vx = start.x - nearest->x, vy = start.y - nearest->y, vz = start.z - nearest->z;
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      tie = std::abs(cz) + std::abs(cx) + std::abs(cy);
    } else {
      tie = best;
    }
    return best;
  }
};

}  // namespace

// The padded grid: one blocked cell around the grid (in z too for 3D grids), so a
// neighbour needs no bounds test.
struct GridPlanner::PaddedLayout {
  int sx, sy, sz;
  int pad, padZ;
  int32_t px, py, pz;
  int32_t pxy;
  std::size_t padded;  ///< cells of the padded grid
  uint32_t index(int x, int y, int z) const { return static_cast<uint32_t>((z + padZ) * pxy + (y + pad) * px + (x + pad)); }
  GridCell cellOf(uint32_t i) const {
    const int z = static_cast<int>(i / static_cast<uint32_t>(pxy));
    const uint32_t r = i - static_cast<uint32_t>(z) * static_cast<uint32_t>(pxy);
    return GridCell{static_cast<int>(r % static_cast<uint32_t>(px)) - pad, static_cast<int>(r / static_cast<uint32_t>(px)) - pad,
                    z - padZ};
  }
};

// What one search reads, set up by plan(); search() copies it into locals.
struct GridPlanner::SearchContext {
  const std::vector<GridCell> &goals;
  GridCell start;
  uint32_t startIndex;
  int32_t px, pxy;
  int pad, padZ;
  const std::vector<Move> &moves;  ///< 3D only
  bool jumpPoints;                 ///< jump point search (2D)
  PriorityKey priority;
};

// Lays the grid out padded (flags_: blocked and goal cells) and sizes g_ and parent_;
// false if the padded grid is too large to index.
bool GridPlanner::padGrid(const PlanningGrid &grid, const std::vector<GridCell> &goals, PaddedLayout &layout) {
  const bool is3D = grid.is3D();
  const int sx = grid.sizeX(), sy = grid.sizeY(), sz = grid.sizeZ();
  const int pad = 1, padZ = is3D ? 1 : 0;
  const int32_t px = sx + 2 * pad, py = sy + 2 * pad, pz = sz + 2 * padZ;
  const int32_t pxy = px * py;
  const std::size_t padded = static_cast<std::size_t>(pxy) * static_cast<std::size_t>(pz);
  if (padded >= std::numeric_limits<int32_t>::max()) return false;
  layout = {sx, sy, sz, pad, padZ, px, py, pz, pxy, padded};
  flags_.assign(padded, kBlocked);
  const std::vector<uint8_t> &mask = grid.blockedMask();
  for (int z = 0; z < sz; ++z)
    for (int y = 0; y < sy; ++y) {
      const uint8_t *src = mask.data() + (static_cast<std::size_t>(z) * sy + y) * sx;
      uint8_t *dst = flags_.data() + layout.index(0, y, z);
      for (int x = 0; x < sx; ++x) dst[x] = src[x] ? kBlocked : 0;
    }
  for (const GridCell &goal : goals) flags_[layout.index(goal.x, goal.y, goal.z)] |= kGoal;

  // Not cleared between plans: only cells flagged kReached in this plan are read.
  if (g_.size() != padded) {
    g_.assign(padded, 0.0);
    parent_.assign(padded, kNoParent);
  }
  clearOpen();
  return true;
}

// The search, instantiated per heuristic, tie rule and 2D/3D so that h and the tie key
// inline into the loop (they were a call through a switch per push) and 2D reads each
// neighbour's flags once. plan() has reached the start (g_, parent_, flags_). Returns the
// padded index of the goal reached, or −1.
template <Heuristic H, bool Cross, bool Flat>
int64_t GridPlanner::search(const SearchContext &c, std::size_t &expanded) {
  // Locals, not reads through c: the loop's byte stores into flags may alias c.
  const std::vector<GridCell> &goals = c.goals;
  const GridCell start = c.start;
  const uint32_t startIndex = c.startIndex;
  const int32_t px = c.px, pxy = c.pxy;
  const int pad = c.pad, padZ = c.padZ;
  const std::vector<Move> &moves = c.moves;
  const PriorityKey priority = c.priority;
  uint8_t *flags = flags_.data();
  double *g = g_.data();
  uint32_t *parents = parent_.data();
  const Estimate<H, Cross, Flat> estimate{goals, start};
  double tie = 0.0;
  const double h0 = estimate(start.x, start.y, start.z, tie);
  const OpenEntry first{priority(0.0, h0, tie), startIndex, kNoParent};
  currentBucket_ = static_cast<std::size_t>(first.key >> kBucketShift);
  pushOpen(first);
  if (c.jumpPoints)
    return jumpPointSearch(startIndex, px, expanded, [&](uint32_t i, double g) {
      const int x = static_cast<int>(i % static_cast<uint32_t>(px)) - pad,
                y = static_cast<int>(i / static_cast<uint32_t>(px)) - pad;
      const double h = estimate(x, y, 0, tie);
      return priority(g, h, tie);
    });
  OpenEntry top{};
  while (popOpen(top)) {
    const uint32_t cur = top.index;
    // A cell sits in the list once per parent that improved it; only the entry of its
    // current parent counts (its first pop has the best g with a consistent h).
    if ((flags[cur] & kClosed) || parents[cur] != top.parent) continue;
    flags[cur] |= kClosed;
    ++expanded;
    if (flags[cur] & kGoal) return cur;
    const double gCur = g[cur];
    // Reach next by a step of cost `step` from cur; x, y, z: next's grid coordinates.
    auto relax = [&](uint32_t next, double step, int x, int y, int z) {
      const double gNext = gCur + step;
      const uint8_t f = flags[next];
      if ((f & kReached) && gNext >= g[next]) return;
      g[next] = gNext;
      parents[next] = cur;
      flags[next] = f | kReached;
      const double h = estimate(x, y, z, tie);
      pushOpen({priority(gNext, h, tie), next, cur});
    };
    if constexpr (Flat) {
      // 2D: the four straight steps, then the diagonals, which need both straight
      // neighbours on their side free (no corner cutting): one flag load per neighbour.
      const int cy = static_cast<int>(cur / static_cast<uint32_t>(px)) - pad,
                cx = static_cast<int>(cur % static_cast<uint32_t>(px)) - pad;
      const uint32_t e = cur + 1, w = cur - 1, s = cur + static_cast<uint32_t>(px), n = cur - static_cast<uint32_t>(px);
      const uint8_t fe = flags[e], fw = flags[w], fs = flags[s], fn = flags[n];
      if ((fe & (kBlocked | kClosed)) == 0) relax(e, 1.0, cx + 1, cy, 0);
      if ((fw & (kBlocked | kClosed)) == 0) relax(w, 1.0, cx - 1, cy, 0);
      if ((fs & (kBlocked | kClosed)) == 0) relax(s, 1.0, cx, cy + 1, 0);
      if ((fn & (kBlocked | kClosed)) == 0) relax(n, 1.0, cx, cy - 1, 0);
      constexpr double kSqrt2 = 1.41421356237309504880;
      const bool freeE = (fe & kBlocked) == 0, freeW = (fw & kBlocked) == 0, freeS = (fs & kBlocked) == 0,
                 freeN = (fn & kBlocked) == 0;
      if (freeE && freeS && (flags[s + 1] & (kBlocked | kClosed)) == 0) relax(s + 1, kSqrt2, cx + 1, cy + 1, 0);
      if (freeW && freeS && (flags[s - 1] & (kBlocked | kClosed)) == 0) relax(s - 1, kSqrt2, cx - 1, cy + 1, 0);
      if (freeE && freeN && (flags[n + 1] & (kBlocked | kClosed)) == 0) relax(n + 1, kSqrt2, cx + 1, cy - 1, 0);
      if (freeW && freeN && (flags[n - 1] & (kBlocked | kClosed)) == 0) relax(n - 1, kSqrt2, cx - 1, cy - 1, 0);
    } else {
      const int cz = static_cast<int>(cur / static_cast<uint32_t>(pxy));
      const uint32_t inLayer = cur - static_cast<uint32_t>(cz) * static_cast<uint32_t>(pxy);
      const int cy = static_cast<int>(inLayer / static_cast<uint32_t>(px)),
                cx = static_cast<int>(inLayer % static_cast<uint32_t>(px));
      for (const Move &m : moves) {
        const uint32_t next = static_cast<uint32_t>(static_cast<int32_t>(cur) + m.offset);
        if (flags[next] & (kBlocked | kClosed)) continue;
        bool cutsCorner = false;
        for (uint8_t k = 0; k < m.cornerCount; ++k)
          if (flags[static_cast<int32_t>(cur) + m.corners[k]] & kBlocked) {
            cutsCorner = true;
            break;
          }
        if (cutsCorner) continue;
        // Grid coordinates (the padding taken off) for the heuristic.
        relax(next, m.cost, cx + m.dx - pad, cy + m.dy - pad, cz + m.dz - padZ);
      }
    }
  }
  return -1;
}

int64_t GridPlanner::runSearch(const SearchContext &c, bool is3D, bool crossTie, std::size_t &expanded) {
  auto withTie = [&]<Heuristic H>() {
    if (is3D) return crossTie ? search<H, true, false>(c, expanded) : search<H, false, false>(c, expanded);
    return crossTie ? search<H, true, true>(c, expanded) : search<H, false, true>(c, expanded);
  };
  switch (options_.heuristic) {
    case Heuristic::Manhattan: return withTie.template operator()<Heuristic::Manhattan>();
    case Heuristic::Chebyshev: return withTie.template operator()<Heuristic::Chebyshev>();
    case Heuristic::Euclidean: return withTie.template operator()<Heuristic::Euclidean>();
    case Heuristic::Octile: return withTie.template operator()<Heuristic::Octile>();
  }
  return -1;
}

// The path from the start to the goal reached, cell by cell.
void GridPlanner::tracePath(uint32_t reached, bool jumpPoints, const PaddedLayout &layout, GridPlan &plan) const {
  const uint32_t *parents = parent_.data();
  for (uint32_t i = reached; i != kNoParent; i = parents[i]) {
    plan.cells.push_back(layout.cellOf(i));
    // JPS parents are jump points on a straight or diagonal line: fill in the cells between.
    const uint32_t parent = parents[i];
    if (!jumpPoints || parent == kNoParent) continue;
    const int32_t step = lineStep(i, parent, layout.px);
    for (uint32_t c = static_cast<uint32_t>(static_cast<int32_t>(i) + step); c != parent;
         c = static_cast<uint32_t>(static_cast<int32_t>(c) + step))
      plan.cells.push_back(layout.cellOf(c));
  }
  std::reverse(plan.cells.begin(), plan.cells.end());
}

// g of every reached cell, in PlanningGrid order; +inf elsewhere.
void GridPlanner::fillCostField(const PaddedLayout &layout, std::size_t cellCount, GridPlan &plan) const {
  const uint8_t *flags = flags_.data();
  const double *g = g_.data();
  const int sx = layout.sx, sy = layout.sy, sz = layout.sz;
  plan.costField.assign(cellCount, std::numeric_limits<double>::infinity());
  double *field = plan.costField.data();
  for (int z = 0; z < sz; ++z)
    for (int y = 0; y < sy; ++y) {
      const uint32_t row = layout.index(0, y, z);
      double *out = field + (static_cast<std::size_t>(z) * sy + y) * sx;
      for (int x = 0; x < sx; ++x)
        if (flags[row + x] & kReached) out[x] = g[row + x];
    }
}

MapResult<GridPlan> GridPlanner::plan(const PlanningGrid &grid, GridCell start, const std::vector<GridCell> &goals) {
  using Result = MapResult<GridPlan>;
  const auto began = std::chrono::steady_clock::now();
  const bool is3D = grid.is3D();
  if (std::string error = requestError(grid, start, goals); !error.empty()) return Result::failure(std::move(error));
  PaddedLayout layout{};
  if (!padGrid(grid, goals, layout)) return Result::failure("planning: the grid is too large");
  const std::vector<Move> moves = movesFor(is3D, layout.px, layout.pxy);

  // Jump point search is for 2D grids only; on 3D grids it is plain A* (same paths).
  const SearchAlgorithm algorithm =
      options_.algorithm == SearchAlgorithm::JumpPointSearch && is3D ? SearchAlgorithm::AStar : options_.algorithm;
  const bool jumpPoints = algorithm == SearchAlgorithm::JumpPointSearch;
  const bool crossTie = options_.tieBreak == TieBreak::CrossProduct;
  const double wg = algorithm == SearchAlgorithm::GreedyBestFirst ? 0.0 : 1.0;
  const double wh = algorithm == SearchAlgorithm::Dijkstra ? 0.0 : 1.0;
  const double span = static_cast<double>(layout.sx) + layout.sy + layout.sz;
  const double tieScale = static_cast<double>(kTieMax) / (crossTie ? 3.0 * span * span : 2.0 * span);
  const SearchContext context{goals,
                              start,
                              layout.index(start.x, start.y, start.z),
                              layout.px,
                              layout.pxy,
                              layout.pad,
                              layout.padZ,
                              moves,
                              jumpPoints,
                              PriorityKey{wg, wh, tieScale}};

  g_[context.startIndex] = 0.0;
  parent_[context.startIndex] = kNoParent;
  flags_[context.startIndex] |= kReached;
  std::size_t expanded = 0;
  const int64_t reached = runSearch(context, is3D, crossTie, expanded);
  clearOpen();
  if (reached < 0)
    return Result::failure("no path: no goal can be reached from the start " + cellText(start, is3D) + " (" +
                           std::to_string(expanded) + " cells explored)");

  GridPlan plan;
  plan.cost = g_[static_cast<std::size_t>(reached)];
  plan.expandedCells = expanded;
  tracePath(static_cast<uint32_t>(reached), jumpPoints, layout, plan);
  const GridCell goalCell = plan.cells.back();
  plan.goalIndex = static_cast<std::size_t>(std::find(goals.begin(), goals.end(), goalCell) - goals.begin());
  if (options_.keepCostField) fillCostField(layout, grid.cellCount(), plan);
  plan.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
  return plan;
}

// Moves the far_ entries that the ring now reaches into it.
void GridPlanner::takeFar() {
  std::size_t kept = 0;
  farMin_ = std::numeric_limits<std::size_t>::max();
  for (const OpenEntry &entry : far_) {
    const std::size_t b = static_cast<std::size_t>(entry.key >> kBucketShift);
    if (b - currentBucket_ < kRing) {
      buckets_[b % kRing].push_back(entry);
      ++bucketed_;
    } else {
      far_[kept++] = entry;
      farMin_ = std::min(farMin_, b);
    }
  }
  far_.resize(kept);
}

bool GridPlanner::popOpen(OpenEntry &e) {
  // Invariants: every front_ entry orders before every entry of the current bucket
  // (sorted_ from sortedNext_ on, and heap_); front_ is empty whenever those are (it
  // only grows while they have a minimum to compare with).
  if (!front_.empty()) {
    e = front_.front();
    front_.front() = front_.back();
    front_.pop_back();
    if (!front_.empty()) siftDown(front_, 0);
    return true;
  }
  if (sortedNext_ == sorted_.size() && heap_.empty()) {
    // Everything left lies in later buckets: the next non-empty one becomes the current
    // bucket, sorted (its entries are only taken off from then on: a sort costs less than
    // a heap's sift per pop). Copied, not swapped: every buffer keeps its capacity, so
    // after the first plans nothing is allocated. Copied without the entries already
    // superseded (their cell closed, or improved since through another parent): with A*
    // most of some buckets — a cell first reached by a sideways step at f + 0.59 is soon
    // reached on the plateau of equal f — one of 40k entries on the office grid.
    const uint32_t *parents = parent_.data();
    const uint8_t *flags = flags_.data();
    sorted_.clear();
    sortedNext_ = 0;
    while (sorted_.empty()) {
      if (bucketed_ == 0) {
        if (far_.empty()) return false;
        currentBucket_ = farMin_ - 1;  // nothing in the ring: skip to the first far entry
      }
      ++currentBucket_;
      if (!far_.empty() && farMin_ - currentBucket_ < kRing) takeFar();
      std::vector<OpenEntry> &bucket = buckets_[currentBucket_ % kRing];
      if (bucket.empty()) continue;
      bucketed_ -= bucket.size();
      for (const OpenEntry &entry : bucket)
        if ((flags[entry.index] & kClosed) == 0 && parents[entry.index] == entry.parent) sorted_.push_back(entry);
      bucket.clear();
    }
    std::sort(sorted_.begin(), sorted_.end(), [](const OpenEntry &x, const OpenEntry &y) { return x.key < y.key; });
  }
  if (heap_.empty() || (sortedNext_ < sorted_.size() && before(sorted_[sortedNext_], heap_.front()))) {
    e = sorted_[sortedNext_++];
    return true;
  }
  e = heap_.front();
  heap_.front() = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) siftDown(heap_, 0);
  return true;
}

void GridPlanner::clearOpen() {
  sorted_.clear();
  sortedNext_ = 0;
  heap_.clear();
  front_.clear();
  if (buckets_.size() != kRing) buckets_.resize(kRing);
  if (bucketed_ > 0)
    for (auto &bucket : buckets_) bucket.clear();
  bucketed_ = 0;
  far_.clear();
  farMin_ = std::numeric_limits<std::size_t>::max();
}

}  // namespace cairn::maps
