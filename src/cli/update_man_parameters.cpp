// update-man-parameters PAGE — rewrites srse-model(7)'s generated PARAMETERS entries in PAGE
// from the parameter table (cli/params_manual.hpp). Not installed: `ninja -C build
// update-man-parameters` runs it on man/srse-model.7.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/params_manual.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: update-man-parameters PAGE\n";
    return 2;
  }
  std::stringstream text;
  {
    std::ifstream in(argv[1]);
    if (!in) {
      std::cerr << "update-man-parameters: " << argv[1] << ": cannot read\n";
      return 1;
    }
    text << in.rdbuf();
  }
  const std::string page = text.str();
  const std::string updated = srse::cli::with_parameters(page);
  if (updated == page) {
    if (page.find(srse::cli::kParametersBegin) == std::string::npos) {
      std::cerr << "update-man-parameters: " << argv[1] << ": no generated entries to update\n";
      return 1;
    }
    return 0;
  }
  // Written beside the page and renamed over it, so a failure leaves the page as it was.
  const std::string temporary = std::string(argv[1]) + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << updated;
    if (!out.flush()) {
      std::cerr << "update-man-parameters: " << temporary << ": cannot write\n";
      return 1;
    }
  }
  if (std::rename(temporary.c_str(), argv[1]) != 0) {
    std::cerr << "update-man-parameters: " << argv[1] << ": cannot replace\n";
    return 1;
  }
  std::cout << "updated " << argv[1] << "\n";
  return 0;
}
