#include <cstdio>
#include <sstream>

#include "interp/program.h"

namespace fxr::interp {

std::string Program::verify() const {
  enum : uint8_t { kFree, kInput, kConstant, kWritten };
  std::vector<uint8_t> state(num_regs, kFree);
  for (uint16_t r : input_regs) {
    if (r >= num_regs) return "input register out of range";
    state[r] = kInput;
  }
  for (const Constant& c : constants) {
    if (c.reg >= num_regs) return "constant register out of range";
    if (state[c.reg] != kFree) return "constant register r" + std::to_string(c.reg) + " is also an input";
    state[c.reg] = kConstant;
  }
  for (size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    if (in.op >= Op::Count) return "instruction " + std::to_string(i) + ": bad opcode";
    int n = op_info(in.op).sources;
    const uint16_t src[3] = {in.a, in.b, in.c};
    for (int s = 0; s < n; ++s) {
      if (src[s] >= num_regs) return "instruction " + std::to_string(i) + ": register out of range";
      if (state[src[s]] == kFree)
        return "instruction " + std::to_string(i) + ": r" + std::to_string(src[s]) + " read before written";
    }
    if (in.op == Op::kill) continue;
    if (in.op == Op::tex) {
      if (in.a >= textures.size()) return "instruction " + std::to_string(i) + ": bad texture operand index";
      const TexOperands& t = textures[in.a];
      if (t.sampler >= num_samplers) return "instruction " + std::to_string(i) + ": sampler slot out of range";
      std::vector<uint16_t> srcs(t.coord, t.coord + 3);
      srcs.push_back(t.extra);
      srcs.insert(srcs.end(), t.gx, t.gx + 3);
      srcs.insert(srcs.end(), t.gy, t.gy + 3);
      if (t.coord[0] == kNoReg) return "instruction " + std::to_string(i) + ": texture without coordinates";
      for (uint16_t r : srcs) {
        if (r == kNoReg) continue;
        if (r >= num_regs || state[r] == kFree)
          return "instruction " + std::to_string(i) + ": texture operand r" + std::to_string(r) + " not readable";
      }
      if (in.d + 4u > num_regs) return "instruction " + std::to_string(i) + ": register out of range";
      for (int c = 0; c < 4; ++c) {
        uint16_t r = uint16_t(in.d + c);
        if (state[r] == kInput || state[r] == kConstant) return "instruction " + std::to_string(i) + ": writes input or constant";
        for (uint16_t x : srcs)
          if (x == r) return "instruction " + std::to_string(i) + ": texture result overlaps an operand";
        state[r] = kWritten;
      }
      continue;
    }
    if (in.d >= num_regs) return "instruction " + std::to_string(i) + ": register out of range";
    if (state[in.d] == kInput || state[in.d] == kConstant)
      return "instruction " + std::to_string(i) + ": writes input or constant r" + std::to_string(in.d);
    if ((in.op == Op::dsx || in.op == Op::dsy) && in.d == in.a)
      return "instruction " + std::to_string(i) + ": derivative writes its own source";
    state[in.d] = kWritten;
  }
  for (uint16_t r : output_regs) {
    if (r >= num_regs || state[r] == kFree) return "output register r" + std::to_string(r) + " never written";
  }
  return {};
}

std::string Program::disassemble(const fx::SourceManager* sm) const {
  std::vector<char> kind(num_regs, 'r');
  std::vector<float> cval(num_regs, 0.0f);
  for (uint16_t r : input_regs) kind[r] = 'v';
  for (const Constant& c : constants) {
    kind[c.reg] = 'c';
    cval[c.reg] = c.value;
  }
  auto reg = [&](uint16_t r) {
    char buf[48];
    if (kind[r] == 'c') {
      std::snprintf(buf, sizeof buf, "%.9g", double(cval[r]));
      return std::string(buf);
    }
    std::snprintf(buf, sizeof buf, "%c%u", kind[r], unsigned(r));
    return std::string(buf);
  };
  std::ostringstream os;
  os << "; " << code.size() << " instructions, " << num_regs << " registers, "
     << input_regs.size() << " inputs, " << output_regs.size() << " outputs\n";
  for (size_t i = 0; i < input_regs.size(); ++i) os << "; in[" << i << "] = v" << input_regs[i] << "\n";
  for (size_t i = 0; i < code.size(); ++i) {
    const Instr& in = code[i];
    const OpInfo& info = op_info(in.op);
    std::string line = "  " + std::to_string(i);
    line.resize(7, ' ');
    line += info.name;
    line.resize(15, ' ');
    if (in.op == Op::tex) {
      const TexOperands& t = textures[in.a];
      static const char* dims[] = {"1d", "2d", "3d", "cube"};
      static const char* modes[] = {"", " bias", " lod", " grad", " fetch"};  // TexMode order
      line += reg(in.d) + ".." + reg(uint16_t(in.d + 3)) + ", s" + std::to_string(t.sampler) + "." +
              dims[int(t.dim)] + modes[int(t.mode)] + " (";
      for (int c = 0; c < 3 && t.coord[c] != kNoReg; ++c) line += (c ? ", " : "") + reg(t.coord[c]);
      line += ")";
      if (t.extra != kNoReg) line += ", " + reg(t.extra);
      for (int c = 0; c < 3 && t.gx[c] != kNoReg; ++c) line += ", dx " + reg(t.gx[c]) + ", dy " + reg(t.gy[c]);
    } else {
      if (in.op != Op::kill) line += reg(in.d);
      const uint16_t src[3] = {in.a, in.b, in.c};
      for (int s = 0; s < info.sources; ++s) line += (s == 0 && in.op == Op::kill ? "" : ", ") + reg(src[s]);
    }
    if (i < locs.size() && locs[i].line) {
      line.resize(std::max<size_t>(line.size() + 1, 44), ' ');
      line += "; ";
      if (sm && locs[i].file < sm->file_count()) line += sm->name(locs[i].file);
      line += ":" + std::to_string(locs[i].line);
      if (sm) {
        std::string_view src_line = sm->line_text(locs[i].file, locs[i].line);
        size_t b = src_line.find_first_not_of(" \t");
        if (b != std::string_view::npos) line += "  " + std::string(src_line.substr(b));
      }
    }
    os << line << "\n";
  }
  for (size_t i = 0; i < output_regs.size(); ++i) os << "; out[" << i << "] = " << reg(output_regs[i]) << "\n";
  return os.str();
}

}  // namespace fxr::interp
