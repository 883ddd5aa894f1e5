// The docs' table of the config settings (settings.h).
#include "pgmorl/settings.h"

#include <sstream>

#include "pgmorl/limits.h"

namespace pgmorl {

std::string settingsMarkdown() {
  std::ostringstream os;
  os << "| section | key | type | range | unit | default | meaning |\n";
  os << "|---|---|---|---|---|---|---|\n";
  // one row: `def` is the struct's initialiser as the declaration writes it
  auto row = [&os](const char* section, const Limit& l, const std::string& def, const std::string& doc) {
    os << "| `" << section << "` | `" << l.name << "` | " << (l.integer ? "count" : "number") << " | " << formatRange(l)
       << " | " << l.unit << " | " << def << " | " << doc << " |\n";
  };
#define PGMORL_ROW(name, type, def, ...) \
  row("evolution", settings::evolution::name, #def, settings::evolution::name.doc);
  PGMORL_EVOLUTION_SETTINGS(PGMORL_ROW)
#undef PGMORL_ROW
  // a name-valued setting: its names, as `a`, `b` (a '|' would end the Markdown cell)
  const Choice& fit = settings::evolution::prediction_fit;
  std::string names = "`";
  for (const char* c = fit.options; *c; ++c) names += *c == '|' ? std::string("`, `") : std::string(1, *c);
  os << "| `evolution` | `" << fit.name << "` | name | " << names << "` | - | " << fit.default_value << " | " << fit.doc
     << " |\n";
#define PGMORL_ROW(name, type, def, ...) row("learner", limits::name, #def, limits::name.doc);
  PGMORL_LEARNER_SETTINGS(PGMORL_ROW)
#undef PGMORL_ROW
#define PGMORL_ROW(name, ...) row("profile_<name>", settings::profile::name, "none", settings::profile::name.doc);
  PGMORL_PROFILE_SETTINGS(PGMORL_ROW)
#undef PGMORL_ROW
  // a profile's optional keys: learner settings, with the learner's range
#define PGMORL_ROW(name) \
  row("profile_<name>", limits::name, "the learner's", "optional: replaces learner/" #name " in this profile's runs");
  PGMORL_PROFILE_OVERRIDES(PGMORL_ROW)
#undef PGMORL_ROW
#define PGMORL_ROW(name, type, def, ...) row("pgmorl_plus", settings::plus::name, #def, settings::plus::name.doc);
  PGMORL_PLUS_SETTINGS(PGMORL_ROW)
#undef PGMORL_ROW
  return os.str();
}

}  // namespace pgmorl
