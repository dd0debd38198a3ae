// inshape/design.hpp - everything about numerical designs in one include: the designer
// (designer.hpp), the named designs (named_designs.hpp) and JSON design specs (design_spec_json.hpp,
// inshape::design). The ZV-ZO closed-form fit zv_zo() is a family (families.hpp).
#pragma once

#include "inshape/design_spec_json.hpp"
#include "inshape/designer.hpp"
#include "inshape/families.hpp"
#include "inshape/named_designs.hpp"
