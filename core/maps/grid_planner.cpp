#include "grid_planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

namespace cairn::maps {

namespace {

constexpr uint8_t kBlocked = 1;
constexpr uint8_t kGoal = 2;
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
          if (std::find(m.corners.begin(), m.corners.begin() + m.cornerCount, off) == m.corners.begin() + m.cornerCount) m.corners[m.cornerCount++] = off;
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
  const int32_t ax = static_cast<int32_t>(a % static_cast<uint32_t>(px)), ay = static_cast<int32_t>(a / static_cast<uint32_t>(px));
  const int32_t bx = static_cast<int32_t>(b % static_cast<uint32_t>(px)), by = static_cast<int32_t>(b / static_cast<uint32_t>(px));
  return (bx > ax) - (bx < ax) + ((by > ay) - (by < ay)) * px;
}

}  // namespace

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
  const uint8_t *flags = flags_.data();
  Node *nodes = nodes_.data();
  const uint32_t reachedStamp = generation_, closedStamp = generation_ + 1;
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
    Node &curNode = nodes[cur];
    if (curNode.stamp == closedStamp) continue;
    curNode.stamp = closedStamp;
    ++expanded;
    if (flags[cur] & kGoal) return cur;
    std::size_t count = 0;
    if (curNode.parent == kNoParent) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx != 0 || dy != 0) dirs[count++] = {static_cast<int8_t>(dx), static_cast<int8_t>(dy)};
    } else {
      const int32_t back = lineStep(cur, curNode.parent, px);  // towards the parent
      const int32_t bx = ((back % px) + px + 1) % px - 1;       // −1, 0, 1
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
    const double gCur = curNode.g;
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
      Node &node = nodes[jp];
      if (node.stamp == closedStamp) continue;
      const int32_t ddx = std::abs(static_cast<int32_t>(jp % static_cast<uint32_t>(px)) - static_cast<int32_t>(cur % static_cast<uint32_t>(px)));
      const int32_t ddy = std::abs(static_cast<int32_t>(jp / static_cast<uint32_t>(px)) - static_cast<int32_t>(cur / static_cast<uint32_t>(px)));
      const double gNext = gCur + (ox != 0 && oy != 0 ? kSqrt2 * ddx : static_cast<double>(ddx + ddy));
      if (node.stamp == reachedStamp && gNext >= node.g) continue;
      node = {gNext, cur, reachedStamp};
      pushOpen({priority(jp, gNext), jp});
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

MapResult<GridPlan> GridPlanner::plan(const PlanningGrid &grid, GridCell start, const std::vector<GridCell> &goals) {
  using Result = MapResult<GridPlan>;
  const auto began = std::chrono::steady_clock::now();
  const bool is3D = grid.is3D();
  if (grid.empty()) return Result::failure("planning: the grid is empty");
  if (grid.cellCount() >= std::numeric_limits<uint32_t>::max()) return Result::failure("planning: the grid is too large");
  if (!grid.contains(start)) return Result::failure("start " + cellText(start, is3D) + " lies outside the grid");
  if (grid.isBlocked(start)) return Result::failure("start " + cellText(start, is3D) + " lies in an obstacle (or within the robot's radius of one)");
  if (goals.empty()) return Result::failure("planning: no goal given");
  for (std::size_t i = 0; i < goals.size(); ++i) {
    std::string name("goal ");
    if (goals.size() > 1) name.append(std::to_string(i + 1)).append(" ");
    if (!grid.contains(goals[i])) return Result::failure(name + cellText(goals[i], is3D) + " lies outside the grid");
    if (grid.isBlocked(goals[i])) return Result::failure(name + cellText(goals[i], is3D) + " lies in an obstacle (or within the robot's radius of one)");
  }

  // The padded grid: one blocked cell around the grid (in z too for 3D grids).
  const int sx = grid.sizeX(), sy = grid.sizeY(), sz = grid.sizeZ();
  const int pad = 1, padZ = is3D ? 1 : 0;
  const int32_t px = sx + 2 * pad, py = sy + 2 * pad, pz = sz + 2 * padZ;
  const int32_t pxy = px * py;
  const std::size_t padded = static_cast<std::size_t>(pxy) * static_cast<std::size_t>(pz);
  if (padded >= std::numeric_limits<int32_t>::max()) return Result::failure("planning: the grid is too large");
  auto paddedIndex = [&](int x, int y, int z) { return static_cast<uint32_t>((z + padZ) * pxy + (y + pad) * px + (x + pad)); };
  flags_.assign(padded, kBlocked);
  const std::vector<uint8_t> &mask = grid.blockedMask();
  for (int z = 0; z < sz; ++z)
    for (int y = 0; y < sy; ++y) {
      const uint8_t *src = mask.data() + (static_cast<std::size_t>(z) * sy + y) * sx;
      uint8_t *dst = flags_.data() + paddedIndex(0, y, z);
      for (int x = 0; x < sx; ++x) dst[x] = src[x] ? kBlocked : 0;
    }
  for (const GridCell &goal : goals) flags_[paddedIndex(goal.x, goal.y, goal.z)] |= kGoal;

  if (nodes_.size() != padded) {
    nodes_.assign(padded, Node{0.0, kNoParent, 0});
    generation_ = 1;
  } else if (generation_ >= std::numeric_limits<uint32_t>::max() - 4) {
    for (Node &node : nodes_) node.stamp = 0;
    generation_ = 1;
  } else {
    generation_ += 2;
  }
  const uint32_t reachedStamp = generation_, closedStamp = generation_ + 1;
  clearOpen();

  const std::vector<Move> moves = movesFor(is3D, px, pxy);
  const uint8_t *flags = flags_.data();
  Node *nodes = nodes_.data();

  // Jump point search is for 2D grids only; on 3D grids it is plain A* (same paths).
  const SearchAlgorithm algorithm = options_.algorithm == SearchAlgorithm::JumpPointSearch && is3D ? SearchAlgorithm::AStar : options_.algorithm;
  const Heuristic heuristic = options_.heuristic;
  const bool crossTie = options_.tieBreak == TieBreak::CrossProduct;
  constexpr double kSqrt2m1 = 0.41421356237309504880, kSqrt3mSqrt2 = 0.31783724519578224;
  auto distance = [heuristic](double ax, double ay, double az) {
    switch (heuristic) {
      case Heuristic::Manhattan: return ax + ay + az;
      case Heuristic::Chebyshev: return std::max({ax, ay, az});
      case Heuristic::Octile: {
        // Sorted |Δ| a ≥ b ≥ c: c √3-steps, b − c √2-steps, a − b straight steps.
        double a = ax, b = ay, c = az;
        if (a < b) std::swap(a, b);
        if (b < c) std::swap(b, c);
        if (a < b) std::swap(a, b);
        return a + kSqrt2m1 * b + kSqrt3mSqrt2 * c;
      }
      case Heuristic::Euclidean: break;
    }
    return std::sqrt(ax * ax + ay * ay + az * az);
  };
  // h and the tie key of a cell; Dijkstra ignores h in f but still breaks ties with it.
  auto estimate = [&](int x, int y, int z, double &tie) {
    double best = std::numeric_limits<double>::infinity();
    const GridCell *nearest = &goals.front();
    for (const GridCell &goal : goals) {
      const double d = distance(std::abs(x - goal.x), std::abs(y - goal.y), std::abs(z - goal.z));
      if (d < best) {
        best = d;
        nearest = &goal;
      }
    }
    if (crossTie) {
      const double ux = x - nearest->x, uy = y - nearest->y, uz = z - nearest->z;
      const double vx = start.x - nearest->x, vy = start.y - nearest->y, vz = start.z - nearest->z;
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      tie = std::abs(cz) + std::abs(cx) + std::abs(cy);
    } else {
      tie = best;
    }
    return best;
  };
  // f as an integer: sums of √2 that are equal on paper tie despite rounding, and the
  // tie key then decides. (A cast, not std::round: that is a library call, and f ≥ 0.)
  // The tie key's scale: its largest value (h, or the cross product) maps to kTieMax.
  const double span = static_cast<double>(sx) + sy + sz;
  const double tieScale = static_cast<double>(kTieMax) / (crossTie ? 3.0 * span * span : 2.0 * span);
  auto priority = [algorithm, tieScale](double g, double h, double tie) {
    const double f = algorithm == SearchAlgorithm::Dijkstra ? g : algorithm == SearchAlgorithm::GreedyBestFirst ? h : g + h;  // A*, JPS: g + h
    const uint64_t fq = std::min(static_cast<uint64_t>(f * (1 << kFractionBits) + 0.5), kFMax);
    const uint64_t tq = std::min(static_cast<uint64_t>(tie * tieScale + 0.5), kTieMax);
    return (fq << kTieBits) | tq;
  };

  const uint32_t startIndex = paddedIndex(start.x, start.y, start.z);
  nodes[startIndex] = {0.0, kNoParent, reachedStamp};
  double tie = 0.0;
  const double h0 = estimate(start.x, start.y, start.z, tie);
  const OpenEntry first{priority(0.0, h0, tie), startIndex};
  currentBucket_ = static_cast<std::size_t>(first.key >> kBucketShift);
  pushOpen(first);

  std::size_t expanded = 0;
  int64_t reached = -1;
  OpenEntry top{};
  if (algorithm == SearchAlgorithm::JumpPointSearch) {
    reached = jumpPointSearch(startIndex, px, expanded, [&](uint32_t i, double g) {
      const int x = static_cast<int>(i % static_cast<uint32_t>(px)) - pad, y = static_cast<int>(i / static_cast<uint32_t>(px)) - pad;
      const double h = estimate(x, y, 0, tie);
      return priority(g, h, tie);
    });
  }
  while (algorithm != SearchAlgorithm::JumpPointSearch && popOpen(top)) {
    const uint32_t cur = top.index;
    Node &curNode = nodes[cur];
    // A cell may sit in the list several times; its first pop has the best g (consistent h).
    if (curNode.stamp == closedStamp) continue;
    curNode.stamp = closedStamp;
    ++expanded;
    if (flags[cur] & kGoal) {
      reached = cur;
      break;
    }
    const int cz = is3D ? static_cast<int>(cur / static_cast<uint32_t>(pxy)) : 0;
    const uint32_t inLayer = cur - static_cast<uint32_t>(cz) * static_cast<uint32_t>(pxy);
    const int cy = static_cast<int>(inLayer / static_cast<uint32_t>(px)), cx = static_cast<int>(inLayer % static_cast<uint32_t>(px));
    const double gCur = curNode.g;
    for (const Move &m : moves) {
      const uint32_t next = static_cast<uint32_t>(static_cast<int32_t>(cur) + m.offset);
      if (flags[next] & kBlocked) continue;
      Node &node = nodes[next];
      if (node.stamp == closedStamp) continue;
      bool cutsCorner = false;
      for (uint8_t k = 0; k < m.cornerCount; ++k)
        if (flags[static_cast<int32_t>(cur) + m.corners[k]] & kBlocked) {
          cutsCorner = true;
          break;
        }
      if (cutsCorner) continue;
      const double gNext = gCur + m.cost;
      if (node.stamp == reachedStamp && gNext >= node.g) continue;
      node = {gNext, cur, reachedStamp};
      // Grid coordinates (the padding taken off) for the heuristic.
      const double h = estimate(cx + m.dx - pad, cy + m.dy - pad, cz + m.dz - padZ, tie);
      pushOpen({priority(gNext, h, tie), next});
    }
  }
  clearOpen();

  auto cellOfPadded = [&](uint32_t i) {
    const int z = static_cast<int>(i / static_cast<uint32_t>(pxy));
    const uint32_t r = i - static_cast<uint32_t>(z) * static_cast<uint32_t>(pxy);
    return GridCell{static_cast<int>(r % static_cast<uint32_t>(px)) - pad, static_cast<int>(r / static_cast<uint32_t>(px)) - pad, z - padZ};
  };
  if (reached < 0)
    return Result::failure("no path: no goal can be reached from the start " + cellText(start, is3D) + " (" + std::to_string(expanded) + " cells explored)");

  GridPlan plan;
  plan.cost = nodes[static_cast<std::size_t>(reached)].g;
  plan.expandedCells = expanded;
  for (uint32_t i = static_cast<uint32_t>(reached); i != kNoParent; i = nodes[i].parent) {
    plan.cells.push_back(cellOfPadded(i));
    // JPS parents are jump points on a straight or diagonal line: fill in the cells between.
    const uint32_t parent = nodes[i].parent;
    if (algorithm != SearchAlgorithm::JumpPointSearch || parent == kNoParent) continue;
    const int32_t step = lineStep(i, parent, px);
    for (uint32_t c = static_cast<uint32_t>(static_cast<int32_t>(i) + step); c != parent; c = static_cast<uint32_t>(static_cast<int32_t>(c) + step)) plan.cells.push_back(cellOfPadded(c));
  }
  std::reverse(plan.cells.begin(), plan.cells.end());
  const GridCell goalCell = plan.cells.back();
  plan.goalIndex = static_cast<std::size_t>(std::find(goals.begin(), goals.end(), goalCell) - goals.begin());
  if (options_.keepCostField) {
    plan.costField.assign(grid.cellCount(), std::numeric_limits<double>::infinity());
    double *field = plan.costField.data();
    for (int z = 0; z < sz; ++z)
      for (int y = 0; y < sy; ++y) {
        const Node *row = nodes + paddedIndex(0, y, z);
        double *out = field + (static_cast<std::size_t>(z) * sy + y) * sx;
        for (int x = 0; x < sx; ++x)
          if (row[x].stamp >= reachedStamp) out[x] = row[x].g;
      }
  }
  plan.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
  return plan;
}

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

void GridPlanner::pushOpen(const OpenEntry &e) {
  const std::size_t b = static_cast<std::size_t>(e.key >> kBucketShift);
  if (b <= currentBucket_) {
    // Below the heap's minimum (A* with the lowest-h rule stepping along a plateau of
    // equal f does this all the time): the small front heap, all of it served first.
    std::vector<OpenEntry> &target = !heap_.empty() && before(e, heap_.front()) ? front_ : heap_;
    target.push_back(e);
    siftUp(target, target.size() - 1);
    return;
  }
  if (b >= buckets_.size()) buckets_.resize(std::max(b + 1, buckets_.size() * 3 / 2));
  buckets_[b].push_back(e);
  ++bucketed_;
}

bool GridPlanner::popOpen(OpenEntry &e) {
  // Invariants: every front_ entry orders before every heap_ entry; front_ is empty
  // whenever heap_ is (it only grows while heap_ has a minimum to compare with).
  std::vector<OpenEntry> *source = &front_;
  if (front_.empty()) {
    source = &heap_;
    if (heap_.empty()) {
      if (bucketed_ == 0) return false;
      // Everything left lies in later buckets: take the next non-empty one as the heap.
      do ++currentBucket_;
      while (buckets_[currentBucket_].empty());
      std::vector<OpenEntry> &bucket = buckets_[currentBucket_];
      bucketed_ -= bucket.size();
      // Copied, not swapped: every buffer keeps its capacity, so after the first plans
      // nothing is allocated (swapping moved buffers between buckets and reallocated).
      heap_.assign(bucket.begin(), bucket.end());
      bucket.clear();
      if (heap_.size() > 1)
        for (std::size_t i = (heap_.size() - 2) / 4 + 1; i-- > 0;) siftDown(heap_, i);
    }
  }
  std::vector<OpenEntry> &h = *source;
  e = h.front();
  h.front() = h.back();
  h.pop_back();
  if (!h.empty()) siftDown(h, 0);
  return true;
}

void GridPlanner::clearOpen() {
  heap_.clear();
  front_.clear();
  if (bucketed_ > 0)
    for (auto &bucket : buckets_) bucket.clear();
  bucketed_ = 0;
}

}  // namespace cairn::maps
