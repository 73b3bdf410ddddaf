#pragma once
// "Did you mean": the known name nearest to a misspelt one, for the unknown-key messages of
// config files, camera files and manifests.
#include <optional>
#include <string>
#include <vector>

namespace sightline::io {

// The entry of `known` with the fewest edits (insert, delete, substitute) from `name`, when at
// most a third of its letters (at least one) differ; nullopt otherwise.
std::optional<std::string> nearest_name(const std::string& name,
                                        const std::vector<std::string>& known);

// "unknown key 'max_rnage' (did you mean 'max_range'?)", or without the suggestion when none
// is close. `what` names the kind: "key", "column".
std::string unknown_name_reason(const std::string& what, const std::string& name,
                                const std::vector<std::string>& known);

}  // namespace sightline::io
