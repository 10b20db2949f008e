#pragma once
// The recorded fields of an Options struct (model/option_fields.hpp) as JSON, keyed by
// their keywords: the parameters a cycle's summary.json and a preparation's record keep
// for resume compatibility.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "model/option_fields.hpp"

namespace granpack {

// The recorded fields of `options` into `record`: numbers and choices as they are, a
// negated flag as the flag's state (!member). `skip`: fields the caller records otherwise
// (or not at all).
template <class Options>
void record_fields(const Options& options, nlohmann::json& record,
                   const std::vector<std::string>& skip = {}) {
  Options::for_each_field(options, [&](const FieldInfo& f, const auto& member) {
    if (!f.recorded || std::find(skip.begin(), skip.end(), f.name) != skip.end()) return;
    using T = std::decay_t<decltype(member)>;
    if constexpr (std::is_same_v<T, bool>)
      record[f.name] = f.negated ? !member : member;
    else if constexpr (std::is_same_v<T, ChoiceRef>)
      record[f.name] = member.get();
    else
      record[f.name] = member;
  });
}

}  // namespace granpack
