#include "store/report_batch.h"

#include <algorithm>
#include <iterator>

namespace cairn {

namespace {
template <typename T>
void moveAppend(std::vector<T> &to, std::vector<T> &from) {
  if (to.empty()) {
    to.swap(from);
  } else {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  }
  from.clear();
}
}  // namespace

std::size_t ReportBatch::rowCount() const {
  std::size_t n = 0;
  forEachTable(*this, *this, [&n](const auto &rows, const auto &) { n += rows.size(); });
  return n;
}

void ReportBatch::append(ReportBatch &&o) {
  forEachTable(*this, o, [](auto &to, auto &from) { moveAppend(to, from); });
}

ReportBatch ReportBatch::takeBack(std::size_t rows) {
  // How many rows each table gives, from the last table backwards.
  ReportBatch back;
  std::vector<std::size_t> sizes;
  forEachTable(*this, back, [&sizes](const auto &from, const auto &) { sizes.push_back(from.size()); });
  std::vector<std::size_t> quota(sizes.size(), 0);
  std::size_t left = rows;
  for (std::size_t i = sizes.size(); i-- > 0 && left > 0;) {
    quota[i] = std::min(left, sizes[i]);
    left -= quota[i];
  }
  std::size_t index = 0;
  forEachTable(*this, back, [&quota, &index](auto &from, auto &to) {
    const auto k = static_cast<std::ptrdiff_t>(quota[index++]);
    if (k == 0) return;
    to.assign(std::make_move_iterator(from.end() - k), std::make_move_iterator(from.end()));
    from.erase(from.end() - k, from.end());
  });
  return back;
}

}  // namespace cairn
