// Checkpoint archives (restart: a run continued from a checkpoint gives the
// same results, bit for bit, as the run that never stopped).
//
// One function per class lists its state for both directions:
//   template <class Archive> void checkpoint(Archive &ar) { ar(x); ar(v); ... }
// CheckpointWriter appends each item's bytes to a buffer; CheckpointReader reads
// them back in the same order into the same members. Items: arithmetic and enum
// values, trivially copyable structs, std::pair and std::string, and
// std::vector of any of these (or of vectors). section("name") writes a tag the reader checks, so a
// checkpoint of another layout fails with a message naming the section instead
// of loading garbage. No deal.II here (fem/ and coupling/ add their vectors).
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dem
{
  template <typename T>
  struct IsVector : std::false_type
  {
  };
  template <typename T>
  struct IsPair : std::false_type
  {
  };
  template <typename A, typename B>
  struct IsPair<std::pair<A, B>> : std::true_type
  {
  };
  template <typename T, typename A>
  struct IsVector<std::vector<T, A>> : std::true_type
  {
  };

  class CheckpointWriter
  {
  public:
    static constexpr bool loading = false;
    template <typename T>
    void operator()(const T &v)
    {
      if constexpr (IsVector<T>::value)
      {
        put_size(v.size());
        if constexpr (std::is_trivially_copyable_v<typename T::value_type> &&
                      !std::is_same_v<typename T::value_type, bool>)
          bytes(v.data(), v.size() * sizeof(typename T::value_type));
        else
          for (const auto &x : v)
            (*this)(x);
      }
      else if constexpr (IsPair<T>::value)
        (*this)(v.first), (*this)(v.second);
      else if constexpr (std::is_same_v<T, std::string>)
      {
        put_size(v.size());
        bytes(v.data(), v.size());
      }
      else
      {
        static_assert(std::is_trivially_copyable_v<T>, "checkpoint: a trivially copyable item");
        bytes(&v, sizeof(T));
      }
    }
    void section(const char *name) { (*this)(std::string(name)); }
    const std::string &data() const { return buf_; }

  private:
    void put_size(std::size_t n)
    {
      const std::uint64_t m = n;
      bytes(&m, sizeof m);
    }
    void bytes(const void *p, std::size_t n) { buf_.append(static_cast<const char *>(p), n); }
    std::string buf_;
  };

  class CheckpointReader
  {
  public:
    static constexpr bool loading = true;
    /// what: the file, for messages
    CheckpointReader(const std::string &data, std::string what)
        : buf_(data)
        , what_(std::move(what))
    {
    }
    template <typename T>
    void operator()(T &v)
    {
      if constexpr (IsVector<T>::value)
      {
        v.resize(get_size());
        if constexpr (std::is_trivially_copyable_v<typename T::value_type> &&
                      !std::is_same_v<typename T::value_type, bool>)
          bytes(v.data(), v.size() * sizeof(typename T::value_type));
        else
          for (auto &x : v)
            (*this)(x);
      }
      else if constexpr (IsPair<T>::value)
        (*this)(v.first), (*this)(v.second);
      else if constexpr (std::is_same_v<T, std::string>)
      {
        v.resize(get_size());
        bytes(v.data(), v.size());
      }
      else
      {
        static_assert(std::is_trivially_copyable_v<T>, "checkpoint: a trivially copyable item");
        bytes(&v, sizeof(T));
      }
    }
    /// Checks the tag the writer put here.
    void section(const char *name)
    {
      std::string got;
      (*this)(got);
      if (got != name)
        throw std::runtime_error(what_ + ": expected the section '" + name + "', found '" +
                                 got.substr(0, 40) +
                                 "' (a checkpoint of another program version or scene)");
    }
    bool at_end() const { return pos_ == buf_.size(); }
    const std::string &what() const { return what_; }

  private:
    std::size_t get_size()
    {
      std::uint64_t m = 0;
      bytes(&m, sizeof m);
      if (m > buf_.size() - pos_ + 1) // no item is smaller than a byte (but empty ones)
        throw std::runtime_error(what_ + ": corrupt (a size beyond the end of the file)");
      return static_cast<std::size_t>(m);
    }
    void bytes(void *p, std::size_t n)
    {
      if (n > buf_.size() - pos_)
        throw std::runtime_error(what_ + ": truncated (ends inside an item)");
      if (n)
        std::memcpy(p, buf_.data() + pos_, n);
      pos_ += n;
    }
    const std::string &buf_;
    std::string what_;
    std::size_t pos_ = 0;
  };
} // namespace dem
