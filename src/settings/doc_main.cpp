// heliest-settings-doc: prints the generated key reference of docs/settings.md (the part between
// its "generated" markers), from the same table the reader and writer use. tests/settings checks
// that the doc holds exactly this text.
#include <iostream>

#include "settings/settings.hpp"

int main() {
  std::cout << heliest::settings::reference_markdown();
  return 0;
}
