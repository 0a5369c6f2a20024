// The order in which a force computation runs its passes over a lattice in pieces
// (temporal blocking, 2026-12-21). A force computation is a sequence of passes, each
// over all elements or over all pairs, in index order: a pass over the pairs reads
// and adds to their two elements, a pass over the elements reads its pairs. Run one
// after the other over 50,000 elements, each pass streams its arrays from memory
// (the lattice ran at 8.2e6 element-steps/s at 4,096 elements, 4.7e6 at 50,176 and
// 3.8e6 at 102,400: tests/bench/RESULTS.md). Where the pairs join elements close in
// index (a lattice numbered row by row), a pass can start on the first elements as
// soon as the pass before it has finished their pairs, and the data of a few rows
// stays in cache from one pass to the next.
//
// PassSchedule::run interleaves the passes so that every pass still visits its items
// in index order, and runs a piece of a pass only when the pass before it is done
// with everything the piece depends on:
//  - a pair after an element pass: both its elements;
//  - an element after a pair pass: all its pairs;
//  - an item after a pass of its own kind: the same item.
// The caller must make sure that these are all the dependencies there are (no pass
// reads what a later pass writes for another item, no sum is shared by two passes);
// then every item sees the same values, in the same order of additions, as in the
// plain sequence, and the results are the same bits. Pairs that join distant
// elements (a wrap of a periodic direction, an arbitrary numbering) only make the
// pieces wait: the schedule falls back towards the plain sequence, never wrong.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dem
{
  enum class PassKind : std::uint8_t
  {
    elements,
    pairs
  };

  class PassSchedule
  {
  public:
    /// Pieces: pair passes run in whole chunks of pair_chunk pairs (the chunks the
    /// passes vectorize over), element passes in blocks of element_block elements;
    /// the first pass advances lead_elements elements or lead_pairs pairs (about as
    /// many elements' pairs in a lattice) per round, the others as far as they may.
    /// (512 elements rather than one block of 64: +5-7 % at 50,176 elements,
    /// bench_dem_lattice 224 200 0, 2026-12-21: longer runs of each array per piece)
    static constexpr std::size_t pair_chunk = 256, element_block = 64;
    static constexpr std::size_t lead_elements = 512, lead_pairs = 6 * pair_chunk;

    /// The dependencies of n elements and np pairs joining elements i[k], j[k].
    void build(std::size_t n, std::size_t np, const std::int32_t *i, const std::int32_t *j);
    bool built_for(std::size_t n, std::size_t np) const { return built_ && n == n_ && np == np_; }
    void clear() { built_ = false; }

    /// Runs the m passes of the given kinds: run(pass, begin, end) does items
    /// [begin, end) of that pass. Every item of every pass is run exactly once.
    template <class Run>
    void run(const PassKind *kinds, std::size_t m, Run &&run);

    /// The largest number of elements the first pass was ahead of the last one's
    /// finished elements during the last run (for a first pass over the pairs, from
    /// the largest end of its pairs): the data in flight between the passes.
    std::size_t window() const { return window_; }
    /// The largest number of pairs the first pass over the pairs was ahead of the
    /// last one at any moment of the last run (after any piece): what scratch by
    /// pair, written by one pass and read by a later one, must hold in flight.
    std::size_t pair_span() const { return pair_span_; }

  private:
    std::size_t total(PassKind k) const { return k == PassKind::elements ? n_ : np_; }
    /// The end of the pieces of a pass of kind `kind` from `from` that may run once the
    /// pass before it (of kind `before`) has done `done` items.
    std::size_t limit(PassKind kind, std::size_t from, PassKind before, std::size_t done) const;

    bool built_ = false;
    std::size_t n_ = 0, np_ = 0;
    /// elements an element pass must have done before pair chunk c may run (the
    /// largest end of chunks 0..c, plus one)
    std::vector<std::uint32_t> chunk_need_;
    /// pairs a pair pass must have done before element block g may run (the largest
    /// pair of an element of blocks 0..g, plus one)
    std::vector<std::uint32_t> block_need_;
    std::size_t window_ = 0, pair_span_ = 0;
  };

  template <class Run>
  void PassSchedule::run(const PassKind *kinds, std::size_t m, Run &&run)
  {
    constexpr std::size_t max_passes = 8;
    if (m == 0 || m > max_passes)
      throw std::invalid_argument("PassSchedule::run: 1 to 8 passes");
    std::size_t done[max_passes] = {};
    window_ = pair_span_ = 0;
    std::size_t finished_elements = 0; // elements whose items the last pass has all done
    const PassKind last = kinds[m - 1];
    std::size_t first_pairs = m, last_pairs = m; // the first and the last pass over the pairs
    for (std::size_t s = 0; s < m; ++s)
      if (kinds[s] == PassKind::pairs)
      {
        first_pairs = std::min(first_pairs, s);
        last_pairs = s;
      }
    for (;;)
    {
      bool left = false;
      for (std::size_t s = 0; s < m; ++s)
      {
        const std::size_t all = total(kinds[s]);
        std::size_t to;
        if (s == 0)
          to = std::min(all, done[0] + (kinds[0] == PassKind::elements ? lead_elements : lead_pairs));
        else
          to = limit(kinds[s], done[s], kinds[s - 1], done[s - 1]);
        if (to > done[s])
        {
          run(s, done[s], to);
          done[s] = to;
          if (first_pairs < m)
            pair_span_ = std::max(pair_span_, done[first_pairs] - done[last_pairs]);
        }
        left = left || done[s] < all;
      }
      finished_elements =
          last == PassKind::elements ? done[m - 1]
                                     : limit(PassKind::elements, finished_elements, last, done[m - 1]);
      // the elements the first pass has reached (a pair pass: its pairs' largest end)
      const std::size_t lead = kinds[0] == PassKind::elements ? done[0]
                               : done[0] == 0                ? 0
                                                             : chunk_need_[(done[0] - 1) / pair_chunk];
      if (lead > finished_elements && lead - finished_elements > window_)
        window_ = lead - finished_elements;
      if (!left)
        return;
    }
  }
} // namespace dem
