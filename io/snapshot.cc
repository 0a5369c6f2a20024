#include "io/snapshot.h"

#include "dem/io_util.h"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace output
{
  namespace
  {
    std::string name(unsigned int index)
    {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "snapshot_%04u.h5", index);
      return buf;
    }

    void check(herr_t rc, const std::string &what)
    {
      if (rc < 0)
        throw std::runtime_error("HDF5: " + what + " failed");
    }

    template <typename T>
    void write_1d(hid_t file, const char *dset, const std::vector<T> &v, hid_t type)
    {
      const hsize_t n = v.size();
      const hid_t space = H5Screate_simple(1, &n, nullptr);
      const hid_t ds = H5Dcreate2(file, dset, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (ds < 0)
        throw std::runtime_error(std::string("HDF5: cannot create dataset ") + dset);
      check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), dset);
      H5Dclose(ds);
      H5Sclose(space);
    }

    template <typename T>
    std::vector<T> read_1d(hid_t file, const char *dset, hid_t type)
    {
      const hid_t ds = H5Dopen2(file, dset, H5P_DEFAULT);
      if (ds < 0)
        throw std::runtime_error(std::string("HDF5: no dataset ") + dset);
      const hid_t space = H5Dget_space(ds);
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space, &n, nullptr);
      std::vector<T> v(n);
      check(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), dset);
      H5Sclose(space);
      H5Dclose(ds);
      return v;
    }
  } // namespace

  SnapshotData collect(const dem::System &s, const std::vector<int> &fragment, double distance)
  {
    SnapshotData d;
    d.time = s.time;
    d.distance = distance;
    const std::size_t n = s.e.n_local;
    d.x.assign(s.e.x.begin(), s.e.x.begin() + n);
    d.y.assign(s.e.y.begin(), s.e.y.begin() + n);
    d.theta.assign(s.e.theta.begin(), s.e.theta.begin() + n);
    d.vx.assign(s.e.vx.begin(), s.e.vx.begin() + n);
    d.vy.assign(s.e.vy.begin(), s.e.vy.begin() + n);
    d.eps_p.assign(s.e.eps_p.begin(), s.e.eps_p.begin() + n);
    d.sigma_eq.resize(n);
    d.sigma_mean.resize(n);
    d.origin.resize(n);
    d.fragment.assign(fragment.begin(), fragment.begin() + n);
    for (std::size_t k = 0; k < n; ++k)
    {
      const double sxx = s.e.sxx[k], syy = s.e.syy[k], sxy = s.e.sxy[k], szz = s.e.szz[k];
      const double m = (sxx + syy + szz) / 3.0;
      const double a = sxx - m, b = syy - m, z = szz - m;
      d.sigma_mean[k] = m;
      d.sigma_eq[k] = std::sqrt(1.5 * (a * a + b * b + z * z + 2.0 * sxy * sxy));
      d.origin[k] = s.e.origin[k];
    }
    return d;
  }

  void write_snapshot(const std::string &dir, unsigned int index, const SnapshotData &d)
  {
    const std::string path = dir + "/" + name(index);
    const std::string tmp = path + ".tmp";
    const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
      throw std::runtime_error("cannot write snapshot " + tmp +
                               " (Output/Directory must be writable)");
    // points as (x, y, 0) triples for XDMF
    std::vector<double> xyz(3 * d.x.size());
    for (std::size_t k = 0; k < d.x.size(); ++k)
      xyz[3 * k] = d.x[k], xyz[3 * k + 1] = d.y[k], xyz[3 * k + 2] = 0.0;
    write_1d(file, "xyz", xyz, H5T_NATIVE_DOUBLE);
    write_1d(file, "x", d.x, H5T_NATIVE_DOUBLE);
    write_1d(file, "y", d.y, H5T_NATIVE_DOUBLE);
    write_1d(file, "rotation", d.theta, H5T_NATIVE_DOUBLE);
    write_1d(file, "vx", d.vx, H5T_NATIVE_DOUBLE);
    write_1d(file, "vy", d.vy, H5T_NATIVE_DOUBLE);
    write_1d(file, "eps_p", d.eps_p, H5T_NATIVE_DOUBLE);
    write_1d(file, "sigma_eq", d.sigma_eq, H5T_NATIVE_DOUBLE);
    write_1d(file, "sigma_mean", d.sigma_mean, H5T_NATIVE_DOUBLE);
    write_1d(file, "origin", d.origin, H5T_NATIVE_INT);
    write_1d(file, "fragment", d.fragment, H5T_NATIVE_INT);
    const std::vector<double> meta = {d.time, d.distance};
    write_1d(file, "time_distance", meta, H5T_NATIVE_DOUBLE);
    H5Fclose(file);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }

  SnapshotData read_snapshot(const std::string &file)
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0)
      throw std::runtime_error("cannot open snapshot " + file);
    SnapshotData d;
    d.x = read_1d<double>(f, "x", H5T_NATIVE_DOUBLE);
    d.y = read_1d<double>(f, "y", H5T_NATIVE_DOUBLE);
    d.theta = read_1d<double>(f, "rotation", H5T_NATIVE_DOUBLE);
    d.vx = read_1d<double>(f, "vx", H5T_NATIVE_DOUBLE);
    d.vy = read_1d<double>(f, "vy", H5T_NATIVE_DOUBLE);
    d.eps_p = read_1d<double>(f, "eps_p", H5T_NATIVE_DOUBLE);
    d.sigma_eq = read_1d<double>(f, "sigma_eq", H5T_NATIVE_DOUBLE);
    d.sigma_mean = read_1d<double>(f, "sigma_mean", H5T_NATIVE_DOUBLE);
    d.origin = read_1d<int>(f, "origin", H5T_NATIVE_INT);
    d.fragment = read_1d<int>(f, "fragment", H5T_NATIVE_INT);
    const auto meta = read_1d<double>(f, "time_distance", H5T_NATIVE_DOUBLE);
    if (meta.size() == 2)
      d.time = meta[0], d.distance = meta[1];
    H5Fclose(f);
    return d;
  }

  void write_xdmf(const std::string &dir, const std::vector<SnapshotData> &snaps,
                  const std::vector<unsigned int> &indices)
  {
    std::ostringstream os;
    os.precision(12);
    os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
          "  <Grid Name=\"elements\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t s = 0; s < snaps.size(); ++s)
    {
      const std::size_t n = snaps[s].x.size();
      const std::string h5 = name(indices[s]);
      os << "   <Grid Name=\"step\" GridType=\"Uniform\">\n    <Time Value=\"" << snaps[s].time
         << "\"/>\n    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
         << "\"/>\n    <Geometry GeometryType=\"XYZ\">\n     <DataItem Dimensions=\"" << n
         << " 3\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">" << h5
         << ":/xyz</DataItem>\n    </Geometry>\n";
      for (const char *a : {"rotation", "vx", "vy", "eps_p", "sigma_eq", "sigma_mean"})
        os << "    <Attribute Name=\"" << a << "\" Center=\"Node\"><DataItem Dimensions=\"" << n
           << "\" Format=\"HDF\" NumberType=\"Float\" Precision=\"8\">" << h5 << ":/" << a
           << "</DataItem></Attribute>\n";
      for (const char *a : {"origin", "fragment"})
        os << "    <Attribute Name=\"" << a << "\" Center=\"Node\"><DataItem Dimensions=\"" << n
           << "\" Format=\"HDF\" NumberType=\"Int\" Precision=\"4\">" << h5 << ":/" << a
           << "</DataItem></Attribute>\n";
      os << "   </Grid>\n";
    }
    os << "  </Grid>\n </Domain>\n</Xdmf>\n";
    dem::write_file_atomic(dir + "/snapshots.xdmf", os.str());
  }
} // namespace output
