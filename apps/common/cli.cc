#include "apps/common/cli.h"

#include <deal.II/base/mpi.h>

#include <deal.II/base/exceptions.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace app
{
  using dealii::ParameterHandler;

  namespace
  {
    /// deal.II's own message without its source location and stack trace.
    std::string clean_message(const dealii::ExceptionBase &e)
    {
      std::ostringstream os;
      e.print_info(os);
      return dealii::Utilities::trim(os.str());
    }

    bool starts_with(const std::string &s, const std::string &prefix)
    {
      return s.compare(0, prefix.size(), prefix) == 0;
    }

    void print_usage(std::ostream &os, const std::string &app)
    {
      os << "Usage: " << app
         << " [--print-parameters[=prm|json]] [--set \"Subsection/Name=value\"]... FILE.prm\n"
            "       "
         << app
         << " --help\n"
            "\n"
            "  FILE.prm                    parameter file (.prm; .json and .xml are accepted too)\n"
            "  --set \"Subsection/Name=value\"\n"
            "  --set=Subsection/Name=value override one entry after reading FILE (repeatable;\n"
            "                              later ones win)\n"
            "  --print-parameters[=prm]    print all parameters with defaults, documentation\n"
            "                              and allowed values as a commented .prm and exit;\n"
            "                              FILE is optional (if given, with --set, the effective\n"
            "                              values are printed)\n"
            "  --print-parameters=json     the same as JSON (with pattern_description)\n"
            "  --help                      this text\n"
            "\n"
            "Exit codes: 0 success, 1 error in FILE, --set or the run, 2 usage error.\n";
    }

    /// "Sub/Name" -> pattern description, from the JSON listing (the only public
    /// way to get at the patterns). Entries are the nodes with a "value" and a
    /// "pattern_description" child; everything else is a subsection.
    void collect_patterns(const boost::property_tree::ptree &node, const std::string &prefix,
                          std::map<std::string, std::string> &out)
    {
      for (const auto &child : node)
      {
        const auto &sub = child.second;
        const auto desc = sub.find("pattern_description");
        if (desc != sub.not_found() && sub.find("value") != sub.not_found())
          out[prefix + child.first] = desc->second.data();
        else
          collect_patterns(sub, prefix + child.first + "/", out);
      }
    }

    /// ParameterHandler::PRM listing (documentation, values, "# default:" for changed
    /// values) with an "# Allowed: <pattern>" comment line above every "set" line,
    /// because the PRM style itself does not show the patterns. Still a valid .prm.
    std::string prm_listing(const ParameterHandler &prm)
    {
      std::ostringstream text;
      prm.print_parameters(text, ParameterHandler::PRM);
      std::map<std::string, std::string> allowed;
      try
      {
        std::ostringstream json;
        prm.print_parameters(json, ParameterHandler::JSON);
        std::istringstream is(json.str());
        boost::property_tree::ptree tree;
        boost::property_tree::read_json(is, tree);
        collect_patterns(tree, "", allowed);
      }
      catch (const std::exception &)
      {
        return text.str(); // plain PRM listing, without the patterns
      }

      std::istringstream in(text.str());
      std::ostringstream out;
      std::vector<std::string> path;
      std::string line;
      while (std::getline(in, line))
      {
        const std::string t = dealii::Utilities::trim(line);
        if (starts_with(t, "subsection "))
          path.push_back(dealii::Utilities::trim(t.substr(11)));
        else if (t == "end" && !path.empty())
          path.pop_back();
        else if (starts_with(t, "set ") && t.find('=') != std::string::npos)
        {
          std::string key;
          for (const auto &p : path)
            key += p + "/";
          key += dealii::Utilities::trim(t.substr(4, t.find('=') - 4));
          const auto it = allowed.find(key);
          if (it != allowed.end())
            out << line.substr(0, line.find_first_not_of(' ')) << "# Allowed: " << it->second
                << "\n";
        }
        out << line << "\n";
      }
      return out.str();
    }

    /// Leaves the subsections entered so far on scope exit (also on throw).
    struct SubsectionPath
    {
      explicit SubsectionPath(ParameterHandler &p)
          : prm(p)
      {
      }
      ~SubsectionPath()
      {
        for (std::size_t k = 0; k < depth; ++k)
          prm.leave_subsection();
      }
      void enter(const std::string &name)
      {
        prm.enter_subsection(name);
        ++depth;
      }
      ParameterHandler &prm;
      std::size_t depth = 0;
    };
  } // namespace

  void apply_override(ParameterHandler &prm, const std::string &assignment)
  {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("expected the form \"Subsection/Name=value\" (no '=' found)");
    const std::string path = assignment.substr(0, eq);
    const std::string value = dealii::Utilities::trim(assignment.substr(eq + 1));

    std::vector<std::string> parts;
    {
      std::istringstream is(path);
      std::string part;
      while (std::getline(is, part, '/'))
        parts.push_back(dealii::Utilities::trim(part));
      if (!path.empty() && path.back() == '/')
        parts.emplace_back();
    }
    if (parts.empty())
      throw std::invalid_argument("no entry name before '='");
    for (const auto &part : parts)
      if (part.empty())
        throw std::invalid_argument("empty subsection or entry name in \"" + path + "\"");

    const std::string name = parts.back();
    parts.pop_back();
    std::string where; // "Material/" etc. for the messages
    for (const auto &part : parts)
      where += part + "/";

    // enter_subsection() would silently create an unknown subsection: check first.
    if (!parts.empty() && !prm.subsection_path_exists(parts))
      throw std::invalid_argument("no subsection \"" + where.substr(0, where.size() - 1) +
                                  "\" is declared (see --print-parameters)");

    SubsectionPath sub(prm);
    for (const auto &part : parts)
      sub.enter(part);
    try
    {
      prm.set(name, value);
    }
    catch (const ParameterHandler::ExcEntryUndeclared &)
    {
      throw std::invalid_argument(
          "no entry \"" + name + "\" is declared in " +
          (parts.empty() ? std::string("the top level")
                         : "subsection \"" + where.substr(0, where.size() - 1) + "\"") +
          " (see --print-parameters)");
    }
    catch (const dealii::ExceptionBase &e)
    {
      // ExcValueDoesNotMatchPattern: "The string <v> does not match the given pattern <...>."
      throw std::invalid_argument("invalid value for " + where + name + ": " + clean_message(e));
    }
  }

  int run_app(int argc, char **argv, const std::string &app_name,
              const std::function<void(ParameterHandler &)> &declare,
              const std::function<int(ParameterHandler &)> &run)
  {
    enum class Print
    {
      none,
      prm,
      json
    };
    Print print = Print::none;
    std::vector<std::string> overrides;
    std::string file;
    // under mpirun every rank parses the same input and meets the same errors:
    // rank 0 reports them, and prints what the apps print (printf and std::cout:
    // the other ranks' standard output goes to /dev/null).
    // An error of the run itself may be one rank's own (a file, a step): each
    // rank that meets one reports it, naming itself, unless it is an input error
    // (std::invalid_argument, the same on every rank)
    const unsigned int rank = dealii::Utilities::MPI::job_supports_mpi()
                                  ? dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)
                                  : 0;
    std::streambuf *const cerr_buf = std::cerr.rdbuf();
    if (rank != 0)
    {
      std::cout.flush();
      if (!std::freopen("/dev/null", "w", stdout))
        std::cout.rdbuf(nullptr);
      std::cerr.rdbuf(nullptr);
    }
    // On more than one rank a failed run aborts the job: a rank that returned
    // would wait in MPI_Finalize for the others, which may wait for it in the
    // next collective (one rank's damaged checkpoint hung the restart so).
    const bool several = dealii::Utilities::MPI::job_supports_mpi() &&
                         dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1;
    auto run_error = [&](const std::string &what, bool input_error)
    {
      if (rank == 0 || !input_error)
      {
        std::cerr.rdbuf(cerr_buf);
        std::cerr << app_name << (rank != 0 ? " (MPI rank " + std::to_string(rank) + ")" : "")
                  << ": error: " << what << std::endl;
      }
      if (several)
        MPI_Abort(MPI_COMM_WORLD, 1);
    };

    for (int i = 1; i < argc; ++i)
    {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h")
      {
        print_usage(std::cout, app_name);
        return 0;
      }
      else if (arg == "--print-parameters" || arg == "--print-parameters=prm")
        print = Print::prm;
      else if (arg == "--print-parameters=json")
        print = Print::json;
      else if (starts_with(arg, "--print-parameters="))
      {
        std::cerr << app_name << ": unknown format in " << arg << " (use prm or json)\n";
        print_usage(std::cerr, app_name);
        return 2;
      }
      else if (arg == "--set")
      {
        if (i + 1 >= argc)
        {
          std::cerr << app_name << ": --set needs an argument \"Subsection/Name=value\"\n";
          print_usage(std::cerr, app_name);
          return 2;
        }
        overrides.emplace_back(argv[++i]);
      }
      else if (starts_with(arg, "--set="))
        overrides.push_back(arg.substr(6));
      else if (arg.size() > 1 && arg[0] == '-')
      {
        std::cerr << app_name << ": unknown option " << arg << "\n";
        print_usage(std::cerr, app_name);
        return 2;
      }
      else if (!file.empty())
      {
        std::cerr << app_name << ": more than one parameter file given (" << file << ", " << arg
                  << ")\n";
        print_usage(std::cerr, app_name);
        return 2;
      }
      else
        file = arg;
    }

    if (file.empty() && print == Print::none)
    {
      std::cerr << app_name << ": no parameter file given\n";
      print_usage(std::cerr, app_name);
      return 2;
    }

    ParameterHandler prm;
    try
    {
      declare(prm);
    }
    catch (const dealii::ExceptionBase &e)
    {
      std::cerr << app_name
                << ": internal error while declaring the parameters: " << clean_message(e) << "\n";
      return 1;
    }

    if (!file.empty())
    {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec) || !std::ifstream(file))
      {
        std::cerr << app_name << ": error: cannot open parameter file " << file
                  << (std::filesystem::exists(file, ec) ? " (not a readable file)"
                                                        : " (no such file)")
                  << "\n";
        return 1;
      }
      try
      {
        prm.parse_input(file);
      }
      catch (const dealii::ExceptionBase &e)
      {
        std::cerr << app_name << ": error in " << file << ": " << clean_message(e) << "\n";
        return 1;
      }
      catch (const std::exception &e) // e.g. boost's JSON/XML parser errors
      {
        std::cerr << app_name << ": error in " << file << ": " << e.what() << "\n";
        return 1;
      }
    }

    for (const auto &o : overrides)
    {
      try
      {
        apply_override(prm, o);
      }
      catch (const dealii::ExceptionBase &e)
      {
        std::cerr << app_name << ": error in --set \"" << o << "\": " << clean_message(e) << "\n";
        return 1;
      }
      catch (const std::exception &e)
      {
        std::cerr << app_name << ": error in --set \"" << o << "\": " << e.what() << "\n";
        return 1;
      }
    }

    if (print != Print::none)
    {
      if (print == Print::json)
        prm.print_parameters(std::cout, ParameterHandler::JSON);
      else
        std::cout << prm_listing(prm);
      std::cout << std::flush;
      return 0;
    }

    try
    {
      return run(prm);
    }
    catch (const dealii::ExceptionBase &e)
    {
      run_error(clean_message(e), false);
      return 1;
    }
    catch (const std::invalid_argument &e)
    {
      run_error(e.what(), true);
      return 1;
    }
    catch (const std::exception &e)
    {
      run_error(e.what(), false);
      return 1;
    }
    catch (...)
    {
      run_error("unknown exception", false);
      return 1;
    }
  }
} // namespace app
