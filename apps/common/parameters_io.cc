#include "apps/common/parameters_io.h"

#include "apps/common/parameter_helpers.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  using detail::fail;
  using detail::num;
  using detail::positive;
  using detail::Subsection;

  namespace
  {
    unsigned int get_unsigned(ParameterHandler &prm, const std::string &name)
    {
      // The Integer patterns have lower bounds >= 1, so the value is positive.
      return static_cast<unsigned int>(prm.get_integer(name));
    }

    /// Strict text -> double: the whole (trimmed) text must be one finite number.
    bool to_double(const std::string &text, double &out)
    {
      const std::string t = dealii::Utilities::trim(text);
      if (t.empty())
        return false;
      errno = 0;
      char *end = nullptr;
      out = std::strtod(t.c_str(), &end);
      return errno == 0 && end == t.c_str() + t.size() && std::isfinite(out);
    }

    const char *plane_state_name(dem::PlaneState s)
    {
      return s == dem::PlaneState::plane_strain ? "plane strain" : "plane stress";
    }
    const char *face_area_name(dem::FaceArea a)
    {
      return a == dem::FaceArea::current ? "current" : "reference";
    }
    const char *bool_name(bool b)
    {
      return b ? "true" : "false";
    }
  } // namespace

  // ----------------------------------------------------------------- Material
  std::vector<std::pair<double, double>> parse_hardening_table(const std::string &text)
  {
    std::vector<std::pair<double, double>> table;
    if (dealii::Utilities::trim(text).empty())
      return table;
    std::istringstream is(text);
    std::string item;
    while (std::getline(is, item, ','))
    {
      const std::string point = dealii::Utilities::trim(item);
      const auto colon = point.find(':');
      double eps = 0, sigma = 0;
      if (point.empty() || colon == std::string::npos ||
          point.find(':', colon + 1) != std::string::npos ||
          !to_double(point.substr(0, colon), eps) || !to_double(point.substr(colon + 1), sigma))
        fail("Material/Hardening table: malformed point \"" + point + "\" in \"" + text +
             "\" (expected a comma-separated list of eps_p:sigma_y "
             "pairs, e.g. \"0:360e6, 0.1:450e6\", or an empty string)");
      if (eps < 0.0 || sigma <= 0.0)
        fail("Material/Hardening table: point \"" + point +
             "\" is invalid (need eps_p >= 0 and sigma_y > 0 Pa)");
      table.emplace_back(eps, sigma);
    }
    // A trailing comma ("0:1e8,") leaves no empty item for getline: reject it too.
    if (dealii::Utilities::trim(text).back() == ',')
      fail("Material/Hardening table: trailing ',' in \"" + text + "\"");
    return table;
  }

  void declare_material(ParameterHandler &prm)
  {
    const dem::Material d;
    Subsection s(prm, "Material");
    prm.declare_entry("Density", num(d.density), Patterns::Double(0),
                      "Mass density rho in kg/m^3 (> 0).");
    prm.declare_entry("Youngs modulus", num(d.youngs_modulus), Patterns::Double(0),
                      "Young's modulus E in Pa (> 0).");
    prm.declare_entry("Poisson ratio", num(d.poisson_ratio), Patterns::Double(-1, 0.5),
                      "Poisson ratio nu, dimensionless, -1 < nu < 0.5 (both bounds excluded).");
    prm.declare_entry("Yield stress", num(d.yield_stress), Patterns::Double(0),
                      "Initial uniaxial yield stress sigma_y0 in Pa (> 0).");
    prm.declare_entry("Hardening modulus", num(d.hardening_modulus), Patterns::Double(0),
                      "Linear hardening slope H = dsigma_y/deps_p in Pa (>= 0); unused if a "
                      "Hardening table is given.");
    prm.declare_entry("Hardening table", "",
                      Patterns::List(Patterns::Tuple(":", Patterns::Double(0), Patterns::Double(0)),
                                     0, 1000, ","),
                      "Tabulated hardening curve as eps_p:sigma_y pairs (plastic strain, "
                      "dimensionless : yield stress in Pa), e.g. \"0:360e6, 0.1:450e6\"; first "
                      "eps_p = 0, increasing; empty = use Yield stress + Hardening modulus.");
    prm.declare_entry("Plasticity", d.plasticity ? "true" : "false", Patterns::Bool(),
                      "true: elastoplastic (von Mises with hardening); false: purely elastic.");
  }

  dem::Material parse_material(ParameterHandler &prm)
  {
    dem::Material m;
    Subsection s(prm, "Material");
    m.density = positive(prm, "Material", "Density", "kg/m^3");
    m.youngs_modulus = positive(prm, "Material", "Youngs modulus", "Pa");
    m.poisson_ratio = prm.get_double("Poisson ratio");
    if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
      fail("Material/Poisson ratio = " + prm.get("Poisson ratio") +
           " is invalid: it must satisfy -1 < nu < 0.5 (nu = 0.5 is incompressible, "
           "nu = -1 has an infinite shear modulus)");
    m.yield_stress = positive(prm, "Material", "Yield stress", "Pa");
    m.hardening_modulus = prm.get_double("Hardening modulus");
    m.hardening_table = parse_hardening_table(prm.get("Hardening table"));
    m.plasticity = prm.get_bool("Plasticity");
    return m;
  }

  // ---------------------------------------------------------------------- DEM
  void declare_dem(ParameterHandler &prm)
  {
    const dem::DEMParameters d;
    Subsection s(prm, "DEM");
    prm.declare_entry("Element size", num(d.element_size), Patterns::Double(0),
                      "Element size d in m: hexagon inscribed diameter, also the thickness "
                      "h_z (> 0).");
    prm.declare_entry("Plane state", plane_state_name(d.plane_state),
                      Patterns::Selection("plane stress|plane strain"),
                      "Out-of-plane state: plane stress (sigma_zz = 0) or plane strain "
                      "(eps_zz = 0).");
    prm.declare_entry("Face area", face_area_name(d.face_area),
                      Patterns::Selection("reference|current"),
                      "Face area of a linked pair: reference (S = S0, nominal tractions) or "
                      "current (S = S0 J R / q, Cauchy-consistent).");
    prm.declare_entry("Time step factor", num(d.time_step_factor), Patterns::Double(0, 10),
                      "Time step as a fraction of d/c_p, dimensionless (> 0); used only if "
                      "Time step = 0.");
    prm.declare_entry("Time step", num(d.time_step), Patterns::Double(0),
                      "Prescribed time step in s; 0 = use Time step factor; refused above "
                      "the stability bound.");
    prm.declare_entry("Damping ratio", num(d.damping_ratio), Patterns::Double(0, 1),
                      "Pair damping as a fraction of critical damping, dimensionless "
                      "(0 = undamped).");
    prm.declare_entry("Allow unstable time step", "false", Patterns::Bool(),
                      "Studies of stability only: a time step above the stability bound is "
                      "taken with a warning instead of refused; the run's instability "
                      "detector stops it when the energy grows.");
    prm.declare_entry("Mass damping", num(d.mass_damping), Patterns::Double(0),
                      "Mass-proportional damping alpha in 1/s (force -alpha m v on every "
                      "element; the coupled model's FE blocks get the same): it drags rigid "
                      "motion, so for quasi-static runs (Run/Press hold time) only (>= 0; 0 = "
                      "off).");
    prm.declare_entry("Plane stress passes", num(d.plane_stress_passes), Patterns::Integer(1, 50),
                      "Maximum number of passes of the plane-stress sigma_zz = 0 loop per "
                      "step (count).");
    prm.declare_entry("Plane stress tolerance", num(d.plane_stress_tolerance), Patterns::Double(0),
                      "Tolerance of the plane-stress loop on |sigma_zz|, dimensionless "
                      "(relative to the yield stress).");
  }

  dem::DEMParameters parse_dem(ParameterHandler &prm)
  {
    dem::DEMParameters p;
    Subsection s(prm, "DEM");
    p.element_size = positive(prm, "DEM", "Element size", "m");
    p.plane_state = prm.get("Plane state") == "plane strain" ? dem::PlaneState::plane_strain
                                                             : dem::PlaneState::plane_stress;
    p.face_area =
        prm.get("Face area") == "current" ? dem::FaceArea::current : dem::FaceArea::reference;
    p.time_step_factor = prm.get_double("Time step factor");
    p.time_step = prm.get_double("Time step");
    if (p.time_step == 0.0 && !(p.time_step_factor > 0.0))
      fail("DEM/Time step factor = " + prm.get("Time step factor") +
           " is invalid: it must be > 0 when DEM/Time step = 0");
    p.damping_ratio = prm.get_double("Damping ratio");
    p.mass_damping = prm.get_double("Mass damping");
    p.allow_unstable_time_step = prm.get_bool("Allow unstable time step");
    p.plane_stress_passes = get_unsigned(prm, "Plane stress passes");
    p.plane_stress_tolerance = prm.get_double("Plane stress tolerance");
    return p;
  }

  // ------------------------------------------------ Contact, welding, fracture
  void declare_interaction(ParameterHandler &prm)
  {
    const dem::InteractionParameters d;
    {
      Subsection s(prm, "Contact");
      prm.declare_entry("Enable", bool_name(d.contacts), Patterns::Bool(),
                        "true: contact search and unlinked contacts (compression only, "
                        "Coulomb friction; DESIGN.md 3.7).");
      prm.declare_entry("Friction coefficient", num(d.friction), Patterns::Double(0, 10),
                        "Coulomb coefficient mu_contact of unlinked contacts, dimensionless "
                        "(the paper gives none; 0.3 by default, recorded in every summary).");
      prm.declare_entry("Skin", num(d.skin), Patterns::Double(0, 10),
                        "Contact-search skin as a fraction of the element size d (> 0); the "
                        "cell lists are rebuilt when an element has moved half of it.");
    }
    {
      Subsection s(prm, "Cold welding");
      prm.declare_entry("Enable", bool_name(d.welding), Patterns::Bool(),
                        "true: unlinked pairs under pressure weld in proportion to their "
                        "plastic work (Eqs. 4, 5).");
      prm.declare_entry("Pressure threshold", num(d.weld_p0), Patterns::Double(0),
                        "p0_weld in Pa: welding proceeds only while -sigma_ij > p0 (paper: "
                        "sigma_y = 360 MPa).");
      prm.declare_entry("Work at threshold", num(d.weld_w0), Patterns::Double(0),
                        "W0_weld in J/m^3: pair plastic work for complete welding at p0 "
                        "(> 0; paper: 141 MJ/m^3).");
      prm.declare_entry("Pressure 1", num(d.weld_p1), Patterns::Double(0),
                        "p1_weld in Pa (> p0): the second point of the linear W_weld(p) of "
                        "Eq. 5.");
      prm.declare_entry("Work at pressure 1", num(d.weld_w1), Patterns::Double(0),
                        "W1_weld in J/m^3 at p1 (> 0; paper: 141 MJ/m^3, W_weld constant).");
    }
    {
      Subsection s(prm, "Fracture");
      prm.declare_entry("Enable", bool_name(d.fracture), Patterns::Bool(),
                        "true: dissipative fracture of linked pairs (Eqs. 6, 7).");
      prm.declare_entry("Work to fracture", num(d.w_fract), Patterns::Double(0),
                        "W_fract in J/m^3: a linked pair starts breaking when one side's "
                        "plastic work since linking reaches it (> 0; paper: 141 MJ/m^3).");
      prm.declare_entry("Fracture strain", num(d.eps_fract_max), Patterns::Double(0, 10),
                        "eps_fract,max: opening and sliding strain from the onset to "
                        "k_link = 0, dimensionless (> 0; paper: 0.05).");
    }
  }

  void parse_interaction(ParameterHandler &prm, dem::DEMParameters &dem)
  {
    dem::InteractionParameters &p = dem.interaction;
    {
      Subsection s(prm, "Contact");
      p.contacts = prm.get_bool("Enable");
      p.friction = prm.get_double("Friction coefficient");
      p.skin = positive(prm, "Contact", "Skin", "");
    }
    {
      Subsection s(prm, "Cold welding");
      p.welding = prm.get_bool("Enable");
      p.weld_p0 = prm.get_double("Pressure threshold");
      p.weld_w0 = positive(prm, "Cold welding", "Work at threshold", "J/m^3");
      p.weld_p1 = prm.get_double("Pressure 1");
      p.weld_w1 = positive(prm, "Cold welding", "Work at pressure 1", "J/m^3");
      if (!(p.weld_p1 > p.weld_p0))
        fail("Cold welding/Pressure 1 = " + prm.get("Pressure 1") +
             " Pa is invalid: it must be > Cold welding/Pressure threshold = " +
             prm.get("Pressure threshold") + " Pa");
    }
    {
      Subsection s(prm, "Fracture");
      p.fracture = prm.get_bool("Enable");
      p.w_fract = positive(prm, "Fracture", "Work to fracture", "J/m^3");
      p.eps_fract_max = positive(prm, "Fracture", "Fracture strain", "");
    }
    if ((p.welding || p.fracture) && !p.contacts)
      fail("Contact/Enable = false but Cold welding/Enable or Fracture/Enable is true: welding "
           "starts from contacts and broken pairs become contacts; enable contacts or disable "
           "both");
  }

  // ----------------------------------------------------------------- Specimen
  void declare_specimen(ParameterHandler &prm)
  {
    const dem::SpecimenParameters d;
    Subsection s(prm, "Specimen");
    prm.declare_entry("Width elements", num(d.width_elements), Patterns::Integer(4, 100000),
                      "Number of elements per row across the specimen (X), count.");
    prm.declare_entry("Height rows", num(d.height_rows), Patterns::Integer(6, 100000),
                      "Number of rows along the loading direction (Y), count, platen rows "
                      "included.");
    prm.declare_entry("Platen rows", num(d.platen_rows), Patterns::Integer(1, 10),
                      "Number of rows held by each platen (first and last rows), count.");
    prm.declare_entry("Load", "tension",
                      Patterns::Selection("tension|compression|tension to failure|press and shear"),
                      "tension or compression (platens move apart / together); tension to "
                      "failure (runs until the specimen is in two pieces; writes "
                      "failure_strain, ultimate_stress_Pa, plastic_work_at_fracture_J_per_m3); "
                      "press and shear (two unlinked blocks, subsection Press and shear).");
    prm.declare_entry("Final strain", num(d.final_strain), Patterns::Double(0, 1),
                      "Nominal axial strain at the end of the test, dimensionless (> 0; "
                      "tension to failure: the largest strain it may run to).");
    prm.declare_entry("Strain rate", num(d.strain_rate), Patterns::Double(0),
                      "Nominal axial strain rate after the ramp in 1/s (> 0).");
    prm.declare_entry("Ramp time", num(d.ramp_time), Patterns::Double(0),
                      "Duration in s of the smooth start of the platen velocity (>= 0).");
    prm.declare_entry("Output points", num(d.output_points), Patterns::Integer(10, 1000000),
                      "Number of rows written to stress_strain.csv, count.");
    prm.declare_entry("Model", "DEM", Patterns::Selection("DEM|FEM"),
                      "DEM: the discrete-element specimen (all loads); FEM: the same "
                      "specimen (width Width elements x d, height Height rows x d sqrt(3)/2) "
                      "as deal.II Q1 elements with J2 plasticity (tension and compression; "
                      "subsection FEM), also under mpirun.");
    prm.declare_entry("Grip rows", "2", Patterns::Integer(0, 100),
                      "Tension to failure: rows next to each platen whose pairs never break "
                      "(grips), count.");
    prm.declare_entry("Notch depth", "1", Patterns::Integer(0, 1000),
                      "Tension to failure: elements removed from each free face at "
                      "mid-height (places the crack), count.");
  }

  dem::SpecimenParameters parse_specimen(ParameterHandler &prm, SpecimenTest &test)
  {
    dem::SpecimenParameters p;
    Subsection s(prm, "Specimen");
    p.width_elements = get_unsigned(prm, "Width elements");
    p.height_rows = get_unsigned(prm, "Height rows");
    p.platen_rows = get_unsigned(prm, "Platen rows");
    const std::string load = prm.get("Load");
    test = load == "compression"          ? SpecimenTest::compression
           : load == "tension to failure" ? SpecimenTest::tension_to_failure
           : load == "press and shear"    ? SpecimenTest::press_and_shear
                                          : SpecimenTest::tension;
    p.mode = test == SpecimenTest::compression ? dem::LoadMode::compression : dem::LoadMode::tension;
    p.to_failure = test == SpecimenTest::tension_to_failure;
    p.final_strain = positive(prm, "Specimen", "Final strain", "");
    p.strain_rate = positive(prm, "Specimen", "Strain rate", "1/s");
    p.ramp_time = prm.get_double("Ramp time");
    p.output_points = get_unsigned(prm, "Output points");
    if (p.to_failure)
    {
      p.grip_rows = static_cast<unsigned int>(prm.get_integer("Grip rows"));
      p.notch_depth = static_cast<unsigned int>(prm.get_integer("Notch depth"));
    }
    return p;
  }

  SpecimenModel parse_specimen_model(ParameterHandler &prm)
  {
    Subsection s(prm, "Specimen");
    return prm.get("Model") == "FEM" ? SpecimenModel::fem : SpecimenModel::dem;
  }

  // ---------------------------------------------------------------------- FEM
  void declare_fem(ParameterHandler &prm)
  {
    const fem::FEMParameters d;
    const fem::FESpecimenParameters ds;
    Subsection s(prm, "FEM");
    prm.declare_entry("Cell size", num(ds.cell_size), Patterns::Double(0),
                      "Cell size in m at the fine face (and in X) (>= 0; 0 = 2 x DEM/Element "
                      "size).");
    prm.declare_entry("Growth ratio", num(ds.growth_ratio), Patterns::Double(1, 4),
                      "Ratio of successive cell heights away from the fine face, "
                      "dimensionless, 1 <= ratio <= 4 (1 = uniform).");
    prm.declare_entry("Max cell size", num(ds.max_size), Patterns::Double(0),
                      "Cap of the graded cell height in m (>= 0; 0 = 4 x Cell size); must "
                      "not be below Cell size.");
    prm.declare_entry("Time step factor", num(d.time_step_factor), Patterns::Double(0, 1),
                      "dt as a fraction of the stability bound (smallest cell / P-wave "
                      "speed), dimensionless, 0 < factor <= 1.");
    prm.declare_entry("Time step", num(d.time_step), Patterns::Double(0),
                      "Prescribed dt in s (>= 0; 0 = use Time step factor); refused above the "
                      "stability bound.");
    prm.declare_entry("Damping ratio", num(ds.damping_ratio), Patterns::Double(0, 10),
                      "Stiffness-proportional (Rayleigh beta) damping as a fraction of critical for the lowest "
                      "axial mode of the specimen, dimensionless, 0 <= ratio <= 10.");
    prm.declare_entry("B-bar", d.bbar ? "true" : "false", Patterns::Bool(),
                      "Mean dilatation (B-bar) in plane strain against volumetric locking in "
                      "plastic flow (plane stress does not lock and ignores it).");
  }

  void parse_fem(ParameterHandler &prm, fem::FEMParameters &fp, fem::FESpecimenParameters &fs)
  {
    Subsection s(prm, "FEM");
    fs.cell_size = prm.get_double("Cell size");
    fs.growth_ratio = prm.get_double("Growth ratio");
    fs.max_size = prm.get_double("Max cell size");
    if (fs.max_size > 0 && fs.cell_size > 0 && fs.max_size < fs.cell_size)
      fail("FEM/Max cell size = " + prm.get("Max cell size") +
           " m is invalid: it must be >= FEM/Cell size (" + prm.get("Cell size") + " m) or 0");
    fp.time_step_factor = positive(prm, "FEM", "Time step factor", "");
    fp.time_step = prm.get_double("Time step");
    fs.damping_ratio = prm.get_double("Damping ratio");
    fp.bbar = prm.get_bool("B-bar");
  }

  // ---------------------------------------------------------- Press and shear
  void declare_press_shear(ParameterHandler &prm)
  {
    const dem::PressShearParameters d;
    Subsection s(prm, "Press and shear");
    prm.declare_entry("Width elements", num(d.width_elements), Patterns::Integer(4, 100000),
                      "Elements per row of both blocks (X, periodic), count.");
    prm.declare_entry("Block rows", num(d.block_rows), Patterns::Integer(3, 100000),
                      "Rows of each block, count.");
    prm.declare_entry("Pressure", num(d.pressure), Patterns::Double(0),
                      "Nominal normal pressure on the interface in Pa (> 0); the contact "
                      "stress of the vertically stacked interface is sqrt(3) times it.");
    prm.declare_entry("Press time", num(d.press_time), Patterns::Double(0),
                      "Ramp of the pressure in s (>= 0).");
    prm.declare_entry("Hold time", num(d.hold_time), Patterns::Double(0),
                      "Time in s the pressure is held before the slide (>= 0).");
    prm.declare_entry("Shear speed", num(d.shear_speed), Patterns::Double(0),
                      "Speed of the base along X in m/s (> 0).");
    prm.declare_entry("Speed ramp", num(d.speed_ramp), Patterns::Double(0),
                      "Ramp of the base speed in s (>= 0).");
    prm.declare_entry("Shear distance", num(d.shear_distance), Patterns::Double(0),
                      "Slide of the base in element sizes d (> 0).");
    prm.declare_entry("Output points", num(d.output_points), Patterns::Integer(10, 1000000),
                      "Rows of press_shear.csv, count.");
  }

  dem::PressShearParameters parse_press_shear(ParameterHandler &prm)
  {
    dem::PressShearParameters p;
    Subsection s(prm, "Press and shear");
    p.width_elements = get_unsigned(prm, "Width elements");
    p.block_rows = get_unsigned(prm, "Block rows");
    p.pressure = positive(prm, "Press and shear", "Pressure", "Pa");
    p.press_time = prm.get_double("Press time");
    p.hold_time = prm.get_double("Hold time");
    p.shear_speed = positive(prm, "Press and shear", "Shear speed", "m/s");
    p.speed_ramp = prm.get_double("Speed ramp");
    p.shear_distance = positive(prm, "Press and shear", "Shear distance", "");
    p.output_points = get_unsigned(prm, "Output points");
    return p;
  }

  // ------------------------------------------------------------------- Output
  void declare_output(ParameterHandler &prm)
  {
    const OutputParameters d;
    Subsection s(prm, "Output");
    prm.declare_entry("Directory", d.directory, Patterns::Anything(),
                      "Directory (path) for all output files of the run; created if missing.");
    prm.declare_entry("Picture", d.picture ? "true" : "false", Patterns::Bool(),
                      "true: also write a PNG plot via gnuplot if gnuplot is available.");
  }

  OutputParameters parse_output(ParameterHandler &prm)
  {
    OutputParameters o;
    Subsection s(prm, "Output");
    o.directory = prm.get("Directory");
    if (dealii::Utilities::trim(o.directory).empty())
      fail("Output/Directory is empty: give a directory name (e.g. output)");
    o.picture = prm.get_bool("Picture");
    return o;
  }
} // namespace app
