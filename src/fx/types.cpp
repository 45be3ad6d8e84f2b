#include <sstream>

#include "fx/ast.h"

namespace fxr::fx {

static int leaf_components(const Type& t) {
  switch (t.kind) {
    case Type::Kind::Scalar:
      return 1;
    case Type::Kind::Vector:
      return t.cols;
    case Type::Kind::Matrix:
      return t.rows * t.cols;
    case Type::Kind::Struct: {
      int n = 0;
      if (t.strct)
        for (const FieldDecl& f : t.strct->fields) n += f.type.total_components();
      return n;
    }
    default: return 0;
  }
}

int Type::components() const {
  int n = leaf_components(*this);
  for (int d : inner_dims) n *= d;
  return n;
}

bool Type::same_as(const Type& o) const {
  if (kind != o.kind || array_size != o.array_size || inner_dims != o.inner_dims) return false;
  switch (kind) {
    case Kind::Scalar: return true;  // scalar kinds convert freely; shapes matter
    case Kind::Vector: return cols == o.cols;
    case Kind::Matrix: return rows == o.rows && cols == o.cols;
    case Kind::Struct: return strct == o.strct;
    case Kind::Object: return object == o.object;
    default: return true;
  }
}

static const char* scalar_name(ScalarKind s) {
  switch (s) {
    case ScalarKind::Bool: return "bool";
    case ScalarKind::Int: return "int";
    case ScalarKind::Uint: return "uint";
    case ScalarKind::Half: return "half";
    case ScalarKind::Float: return "float";
    case ScalarKind::Double: return "double";
  }
  return "float";
}

std::string Type::str() const {
  std::ostringstream os;
  switch (kind) {
    case Kind::Void: os << "void"; break;
    case Kind::Error: os << "<error>"; break;
    case Kind::Scalar:
      os << scalar_name(scalar) << (vector1 ? "1" : "");
      break;
    case Kind::Vector: os << scalar_name(scalar) << int(cols); break;
    case Kind::Matrix: os << scalar_name(scalar) << int(rows) << "x" << int(cols); break;
    case Kind::Struct: os << "struct " << (strct ? strct->name : "?"); break;
    case Kind::Object: {
      static const char* names[] = {"none", "string", "texture", "texture1D", "texture2D",
                                    "texture3D", "textureCUBE", "sampler", "sampler1D",
                                    "sampler2D", "sampler3D", "samplerCUBE", "vertexshader",
                                    "pixelshader", "geometryshader", "hullshader",
                                    "domainshader", "computeshader", "stateobject", "buffer"};
      static_assert(sizeof(names) / sizeof(names[0]) == size_t(ObjectKind::Buffer) + 1);
      if (!spelling.empty()) os << spelling;
      else os << names[int(object)];
      break;
    }
  }
  if (array_size) os << "[" << array_size << "]";
  for (int d : inner_dims) os << "[" << d << "]";
  return os.str();
}

}  // namespace fxr::fx
