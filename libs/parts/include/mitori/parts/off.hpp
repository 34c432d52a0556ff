// Models as OFF text, the format contact::Polyhedron loads (see polyhedron.hpp).
#pragma once

#include <string>
#include <vector>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::parts {

// OFF text of `model`: the header, `comment_lines` as "# ..." lines, the counts (edges
// included), one vertex a line, one face a line. Coordinates in metres with nine decimals
// (trailing zeros beyond three dropped: a nanometre is far below any machining and far above
// double rounding); when that rounding would break the loader's planarity or convexity checks
// or move a vertex, every coordinate is written exactly instead (the shortest
// text that reads back as the same double), so the
// text always reloads to the same model. `face_notes`, when given (one per face), end the face
// lines as comments ("4 0 3 2 1   # bottom (-z)").
std::string to_off(const contact::Polyhedron& model, const std::vector<std::string>& comment_lines,
                   const std::vector<std::string>& face_notes = {});

}  // namespace mitori::parts
