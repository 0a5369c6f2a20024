// PassSchedule (pass_schedule.h): the dependencies of the pieces.
#include "pass_schedule.h"

namespace dem
{
  void PassSchedule::build(std::size_t n, std::size_t np, const std::int32_t *i,
                           const std::int32_t *j)
  {
    n_ = n, np_ = np;
    chunk_need_.assign((np + pair_chunk - 1) / pair_chunk, 0);
    std::uint32_t need = 0;
    for (std::size_t k = 0; k < np; ++k)
    {
      need = std::max(need, static_cast<std::uint32_t>(std::max(i[k], j[k])) + 1u);
      chunk_need_[k / pair_chunk] = need;
    }
    // the last pair of each element (pairs in index order: the last write wins)
    std::vector<std::uint32_t> last(n, 0);
    for (std::size_t k = 0; k < np; ++k)
      last[static_cast<std::size_t>(i[k])] = last[static_cast<std::size_t>(j[k])] =
          static_cast<std::uint32_t>(k) + 1u;
    block_need_.assign((n + element_block - 1) / element_block, 0);
    need = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      need = std::max(need, last[k]);
      block_need_[k / element_block] = need;
    }
    built_ = true;
  }

  std::size_t PassSchedule::limit(PassKind kind, std::size_t from, PassKind before,
                                  std::size_t done) const
  {
    if (kind == before)
      return done;
    if (done == total(before))
      return total(kind);
    if (kind == PassKind::pairs)
    {
      std::size_t c = from / pair_chunk;
      while (c < chunk_need_.size() && chunk_need_[c] <= done)
        ++c;
      return std::min(np_, c * pair_chunk);
    }
    std::size_t g = from / element_block;
    while (g < block_need_.size() && block_need_[g] <= done)
      ++g;
    return std::min(n_, g * element_block);
  }
} // namespace dem
