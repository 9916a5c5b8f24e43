// The toolkit's version, as recorded in every manifest.json.
#pragma once

namespace graspscope {

const char* version();

}  // namespace graspscope
