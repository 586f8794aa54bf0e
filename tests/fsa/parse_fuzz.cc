// libFuzzer target for the parser: any input either parses to a formula
// that prints and re-parses to itself, or yields located errors that format
// without crashing; small formulas also build an automaton.

#include <cstddef>
#include <cstdint>
#include <string>

#include "base/check.h"
#include "fsa/automaton.h"
#include "fsa/parse.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace agrl::fsa;
  std::string text(reinterpret_cast<const char*>(data), size);
  ParseOptions o;
  o.free_atoms = true;
  ParseResult r = Parse(text, o);
  if (!r.ok()) {
    AGRL_CHECK(r.formula.is_null(), "errors and a formula");
    for (const Diagnostic& d : r.errors) {
      AGRL_CHECK(d.location.line >= 1 && d.location.column >= 1, "bad location");
      AGRL_CHECK(d.location.offset <= text.size(), "location past the end");
    }
    (void)FormatDiagnostics(Source{"fuzz", text}, r.errors);
    return 0;
  }
  std::string printed = r.formula.ToString();
  ParseResult again = Parse(printed, o);
  AGRL_CHECK(again.ok() && again.formula == r.formula, "print does not re-parse to itself");
  if (r.formula.Atoms().size() <= 6 && r.formula.size() <= 40) {
    Automaton a = Automaton::Build(r.formula);
    AGRL_CHECK(a.num_states() >= 1, "empty automaton");
  }
  return 0;
}
