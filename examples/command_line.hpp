#pragma once
// The example programs' command lines, through CLI11 (Debian's libcli11-dev), so that all of them
// behave alike: --help prints the options and exits 0; an unknown option, a missing value, a
// value that is not a number or not one of the choices prints the program's name and what is
// wrong, and exits 2; a program's own errors (files, shapes) exit 1.
//   CLI::App app{"what the program does", "name"};
//   app.add_option("--faces", faces, "face budget");  ...
//   if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <string>

namespace smf_examples {

// Options kept as text and looked up by name after parsing, for programs that check and convert
// their values themselves (with messages that name the option).
class TextOptions {
 public:
  CLI::Option* add(CLI::App& app, const std::string& name, const std::string& help) {
    return app.add_option("--" + name, values_[name], help);  // std::map nodes do not move
  }
  // The options given on the command line, by name without "--".
  std::map<std::string, std::string> given(const CLI::App& app) const {
    std::map<std::string, std::string> out;
    for (const auto& [name, value] : values_)
      if (app.count("--" + name) > 0) out[name] = value;
    return out;
  }

 private:
  std::map<std::string, std::string> values_;
};

// A value that must be a number for which ok(value) holds, described as `what` (CLI11's own range
// checks print the whole double range in their messages).
inline CLI::Validator number_that(bool (*ok)(double), const std::string& what) {
  return CLI::Validator(
      [ok, what](std::string& v) {
        try {
          size_t used = 0;
          if (ok(std::stod(v, &used)) && used == v.size()) return std::string();
        } catch (const std::exception&) {
        }
        return "must be a number " + what + ", got '" + v + "'";
      },
      what);
}
inline CLI::Validator positive() { return number_that([](double x) { return x > 0; }, "> 0"); }
inline CLI::Validator non_negative() { return number_that([](double x) { return x >= 0; }, ">= 0"); }

// -1: go on; otherwise the exit code.
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n(" << app.get_name() << " --help lists the options)\n";
    return 2;
  }
}

// A program's own error on stderr as "name: what", without the name twice where the library
// function of the same name already leads the message (smf::make_dataset's "make_dataset: ...").
inline void print_error(const std::string& name, const std::exception& e) {
  const std::string what = e.what(), lead = name + ": ";
  std::cerr << (what.rfind(lead, 0) == 0 ? what : lead + what) << "\n";
}

}  // namespace smf_examples
