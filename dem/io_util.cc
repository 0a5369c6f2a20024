#include "io_util.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dem
{
  void write_file_atomic(const std::string &path, const std::string &text)
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      if (!f)
        throw std::runtime_error("cannot open " + tmp + " for writing");
      f << text;
      f.flush();
      if (!f)
        throw std::runtime_error("writing " + tmp + " failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }

  void make_directories(const std::string &path)
  {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec)
      throw std::runtime_error("cannot create directory " + path + ": " + ec.message());
  }
} // namespace dem
