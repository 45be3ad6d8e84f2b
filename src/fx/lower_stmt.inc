// Statements and the shader entry/exit of the lowering (part of lower.cpp's translation
// unit: the Lowerer class is local to it).
namespace {

void Lowerer::stmt(const Stmt* s) {
  if (!s || failed) return;
  if (never_active()) return;  // dead code costs nothing
  SourceLoc saved_loc = b.loc();
  b.set_loc(s->loc);
  switch (s->kind) {
    case StmtKind::Block:
      for (const Stmt* c : static_cast<const BlockStmt*>(s)->stmts) stmt(c);
      break;
    case StmtKind::Decl:
      for (const VarDecl* v : static_cast<const DeclStmt*>(s)->vars) {
        // A static local is initialised once and keeps its value across calls.
        if ((v->storage & kStatic) && vars_.count(v)) continue;
        Value init = v->init ? init_value(v->init, v->type) : zeros(v->type.total_components());
        // A declaration under a predicate still defines the variable (scoped to the block);
        // its value outside the predicate does not matter.
        vars_[v] = init;
      }
      break;
    case StmtKind::ExprStmt:
      expr(static_cast<const ExprStmt*>(s)->expr);
      break;
    case StmtKind::If: {
      auto* i = static_cast<const IfStmt*>(s);
      Value cv = convert(expr(i->cond), i->cond->type, Type::scalar_of(ScalarKind::Bool));
      VReg c = cv[0];
      VReg outer = pred_;
      bool outer_has = has_pred_;
      VReg base = active();
      pred_ = b.emit(Op::land, base, c);
      has_pred_ = true;
      stmt(i->then_stmt);
      if (i->else_stmt) {
        pred_ = b.emit(Op::land, base, b.emit(Op::lnot, c));
        stmt(i->else_stmt);
      }
      pred_ = outer;
      has_pred_ = outer_has;
      break;
    }
    case StmtKind::For:
    case StmtKind::While:
    case StmtKind::DoWhile: {
      const Stmt* init = nullptr;
      const Expr* cond = nullptr;
      const Expr* step = nullptr;
      const Stmt* body = nullptr;
      bool do_while = s->kind == StmtKind::DoWhile;
      if (s->kind == StmtKind::For) {
        auto* f = static_cast<const ForStmt*>(s);
        init = f->init;
        cond = f->cond;
        step = f->step;
        body = f->body;
      } else {
        auto* w = static_cast<const WhileStmt*>(s);
        cond = w->cond;
        body = w->body;
      }
      stmt(init);
      loops_.push_back(Loop{k(0.0f), k(0.0f)});
      int iter = 0;
      for (;; ++iter) {
        bool endless = true;  // no condition, or a constant true one, this iteration
        if (iter >= kMaxUnroll) {
          error("E5003", s->loc, "loop does not end within " + std::to_string(kMaxUnroll) +
                                     " iterations with constant bounds (dynamic loops are not implemented)");
          break;
        }
        if (!do_while || iter > 0) {
          if (cond) {
            Value cv = convert(expr(cond), cond->type, Type::scalar_of(ScalarKind::Bool));
            float v;
            if (b.is_constant(cv[0], &v)) {
              if (v == 0.0f) break;
            } else {
              endless = false;
              // A varying condition: the lanes where it fails stop (as a break). When it is
              // false on every lane still running (no break or return taken), the unrolling
              // ends here.
              float go;
              if (b.constant_if_zero(cv[0], running_flags(), &go) && go == 0.0f) break;
              Loop& l = loops_.back();
              VReg stop = b.emit(Op::land, active(), b.emit(Op::lnot, cv[0]));
              l.broken = b.emit(Op::lor, l.broken, stop);
              // D3D9's loop / rep counters stop at 255 iterations: lanes still running then
              // stop too.
              if (iter >= 255) break;
            }
          }
        }
        if (never_active()) break;
        loops_.back().continued = k(0.0f);
        stmt(body);
        loops_.back().continued = k(0.0f);
        if (never_active()) break;
        if (endless && proven_inactive()) break;
        if (step) expr(step);
      }
      loops_.pop_back();
      break;
    }
    case StmtKind::Return: {
      auto* r = static_cast<const ReturnStmt*>(s);
      if (frames_.empty()) break;
      VReg p = active();
      // Evaluate first: the value may inline calls, which grow frames_ (and would leave a
      // reference to its back() dangling).
      Value v;
      if (r->value) v = convert(expr(r->value), r->value->type, frames_.back().fn->return_type);
      Frame& fr = frames_.back();
      for (size_t i = 0; i < fr.ret.size() && i < v.size(); ++i) fr.ret[i] = b.emit(Op::sel, p, v[i], fr.ret[i]);
      fr.returned = b.emit(Op::lor, fr.returned, p);
      break;
    }
    case StmtKind::Break:
    case StmtKind::Continue: {
      if (loops_.empty()) {
        error("E3002", s->loc, s->kind == StmtKind::Break ? "break outside a loop" : "continue outside a loop");
        break;
      }
      VReg p = active();
      Loop& l = loops_.back();
      if (s->kind == StmtKind::Break) l.broken = b.emit(Op::lor, l.broken, p);
      else l.continued = b.emit(Op::lor, l.continued, p);
      break;
    }
    case StmtKind::Discard:
      if (opts_.profile.stage != ShaderStage::Pixel) {
        error("E5002", s->loc, "discard is only allowed in a pixel shader");
        break;
      }
      b.kill(active());
      break;
    case StmtKind::Switch: {
      // switch as a chain of equality predicates with fall-through; break leaves it.
      auto* sw = static_cast<const SwitchStmt*>(s);
      Value v = expr(sw->value);
      loops_.push_back(Loop{k(0.0f), k(0.0f)});
      VReg outer = pred_;
      bool outer_has = has_pred_;
      VReg base = active();
      VReg any_match = k(0.0f);
      for (const SwitchCase& c : sw->cases)
        if (c.value) any_match = b.emit(Op::lor, any_match, b.emit(Op::seq, v[0], expr(c.value)[0]));
      VReg falling = k(0.0f);
      for (const SwitchCase& c : sw->cases) {
        VReg match = c.value ? b.emit(Op::seq, v[0], expr(c.value)[0]) : b.emit(Op::lnot, any_match);
        falling = b.emit(Op::lor, falling, match);
        pred_ = b.emit(Op::land, base, falling);
        has_pred_ = true;
        for (const Stmt* x : c.stmts) stmt(x);
      }
      pred_ = outer;
      has_pred_ = outer_has;
      loops_.pop_back();
      break;
    }
    case StmtKind::Empty:
      break;
  }
  b.set_loc(saved_loc);
}

// The registers of a parameter or return value: per semantic, the indices of the value's
// scalars it carries. Structs expand to their fields' semantics; arrays and matrices take
// successive semantic indices, a matrix one per column (per row when row_major), as fxc lays
// out varyings (entry-point-semantics.shader_test: float4x2 tp[2] : TEXCOORD0 is TEXCOORD0..3).
void Lowerer::io_entries(const Type& t, const std::string& semantic, SourceLoc loc, int base,
                         std::vector<IoEntry>* out) {
  if (t.kind == Type::Kind::Struct && t.array_size) {
    // An array of structs: every element's fields take the fields' own semantics
    // (entry-point-semantics.shader_test: the elements get the same indexes).
    Type e = t.element();
    for (int a = 0; a < t.array_size; ++a) io_entries(e, semantic, loc, base + a * e.total_components(), out);
    return;
  }
  if (t.kind == Type::Kind::Struct) {
    int off = 0;
    for (const FieldDecl& f : t.strct->fields) {
      io_entries(f.type, f.semantic, f.loc, base + off, out);
      off += f.type.total_components();
    }
    return;
  }
  if (semantic.empty()) {
    error("E5001", loc, "shader input or output has no semantic");
    IoEntry e;
    for (int i = 0; i < t.total_components(); ++i) e.comps.push_back(base + i);
    out->push_back(e);
    return;
  }
  std::string canon = canonical_semantic(semantic);
  size_t d = canon.find_last_not_of("0123456789");
  std::string stem = canon.substr(0, d + 1);
  int index = std::stoi(canon.substr(d + 1));
  Type e = t.leaf();
  int count = t.leaf_count();
  int size = e.total_components();
  for (int a = 0; a < count; ++a) {
    int eb = base + a * size;
    if (e.kind == Type::Kind::Matrix) {
      int regs = e.row_major ? e.rows : e.cols, per = e.row_major ? e.cols : e.rows;
      for (int r = 0; r < regs; ++r) {
        IoEntry x{stem + std::to_string(index++), {}};
        for (int c = 0; c < per; ++c) x.comps.push_back(eb + (e.row_major ? r * e.cols + c : c * e.cols + r));
        out->push_back(x);
      }
      continue;
    }
    if (e.kind == Type::Kind::Struct) {
      io_entries(e, {}, loc, eb, out);
      continue;
    }
    IoEntry x{stem + std::to_string(index++), {}};
    for (int c = 0; c < size; ++c) x.comps.push_back(eb + c);
    out->push_back(x);
  }
}

bool Lowerer::run(const FunctionDecl* entry, LoweredShader* out) {
  const bool pixel = opts_.profile.stage == ShaderStage::Pixel;
  // Static globals with initializers are computed once, before the entry's body.
  // Inputs: the non-uniform parameters, in order.
  // `compile PROFILE fn(args)`: the arguments bind fn's uniform parameters in order (as the
  // checker matched them), wherever those stand among the varying ones.
  size_t next_bound = 0;
  int next_input = 0;
  std::vector<ShaderSignatureEntry> inputs;
  for (size_t i = 0; i < entry->params.size(); ++i) {
    const VarDecl* p = entry->params[i];
    if ((p->storage & kUniform) && next_bound < opts_.bound_args.size()) {
      const Expr* a = opts_.bound_args[next_bound++];
      if (p->type.kind == Type::Kind::Object) {  // a sampler: an alias of the one passed
        int element = 0;
        if (const VarDecl* target = sampler_of(a, &element)) object_alias_[p] = {target, element};
        continue;
      }
      vars_[p] = convert(expr(a), a->type, p->type);
      continue;
    }
    if (p->storage & kUniform) {
      vars_[p] = opts_.uniform_inputs ? uniform_input(p) : zeros(p->type.total_components());
      continue;
    }
    if ((p->storage & kOut) && !(p->storage & kIn)) {
      vars_[p] = zeros(p->type.total_components());
      continue;
    }
    std::vector<IoEntry> ents;
    io_entries(p->type, p->semantic, p->loc, 0, &ents);
    b.set_loc(p->loc);
    Value v = zeros(p->type.total_components());
    for (const IoEntry& ie : ents) {
      const std::string& sem = ie.semantic;
      int n = int(ie.comps.size());
      ShaderSignatureEntry e{sem, n, next_input, 0};
      inputs.push_back(e);
      bool colour_in = pixel && opts_.profile.major < 3 && sem.rfind("COLOR", 0) == 0;
      for (int c = 0; c < n; ++c) {
        VReg in = b.input();
        ++next_input;
        // ps < 3_0 colour inputs arrive saturated (d3d9-reference §1.9).
        v[size_t(ie.comps[size_t(c)])] = colour_in ? b.emit(Op::sat, in) : in;
      }
    }
    vars_[p] = v;
  }
  frames_.push_back(Frame{entry, zeros(entry->return_type.total_components()), k(0.0f)});
  pred_ = k(1.0f);
  has_pred_ = true;
  stmt(entry->body);
  Value ret = frames_.back().ret;
  frames_.pop_back();
  if (failed) return false;

  // Outputs: the return value (by its or its fields' semantics) and out parameters.
  std::vector<std::pair<std::string, Value>> outs;
  {
    std::vector<IoEntry> ents;
    if (!entry->return_type.is_void()) io_entries(entry->return_type, entry->return_semantic, entry->loc, 0, &ents);
    for (const IoEntry& ie : ents) {
      Value v;
      for (int c : ie.comps) v.push_back(ret[size_t(c)]);
      outs.emplace_back(ie.semantic, v);
    }
    for (const VarDecl* p : entry->params) {
      if (!(p->storage & kOut) || (p->storage & kUniform)) continue;
      std::vector<IoEntry> pe;
      io_entries(p->type, p->semantic, p->loc, 0, &pe);
      const Value& pv = vars_[p];
      for (const IoEntry& ie : pe) {
        Value v;
        for (int c : ie.comps) v.push_back(pv[size_t(c)]);
        outs.emplace_back(ie.semantic, v);
      }
    }
  }
  if (failed) return false;
  std::vector<VReg> out_regs;
  std::vector<ShaderSignatureEntry> outputs;
  bool has_position = false;
  for (size_t i = 0; i < outs.size(); ++i) {
    const std::string& sem = outs[i].first;
    for (size_t j = 0; j < i; ++j)
      if (!sem.empty() && outs[j].first == sem) {
        error("E5001", entry->loc, "output semantic " + sem + " is written twice");
        return false;
      }
    if ((sem == "PSIZE0" || sem == "FOG0") && outs[i].second.size() != 1) {
      error("E5001", entry->loc, "output semantic " + sem + " must be a scalar");
      return false;
    }
  }
  for (auto& [sem, v] : outs) {
    if (sem.empty()) continue;
    bool keep = true;
    if (!pixel) {
      if (sem == "POSITION0") has_position = true;
      if (!opts_.keep_outputs.empty() && sem != "POSITION0")
        keep = std::find(opts_.keep_outputs.begin(), opts_.keep_outputs.end(), sem) != opts_.keep_outputs.end();
    }
    if (!keep) continue;
    bool saturate = (!pixel && opts_.profile.major < 3 && sem.rfind("COLOR", 0) == 0);
    outputs.push_back(ShaderSignatureEntry{sem, int(v.size()), int(out_regs.size()), 0});
    for (VReg r : v) out_regs.push_back(saturate ? b.emit(Op::sat, r) : r);
  }
  if (!pixel && !has_position) {
    error("E5001", entry->loc, "vertex shader '" + entry->name + "' does not write POSITION");
    return false;
  }
  std::vector<int> input_map;
  std::string d_ir, d_dce;
  b.finish(out_regs, &out->program, &input_map, opts_.dump ? &d_ir : nullptr, opts_.dump ? &d_dce : nullptr);
  if (opts_.dump) {
    out->dumps.push_back("flatten+fold:\n" + d_ir);
    out->dumps.push_back("dce:\n" + d_dce);
  }
  // Keep only the input entries whose scalars are still read; renumber.
  out->inputs.clear();
  for (const ShaderSignatureEntry& e : inputs) {
    ShaderSignatureEntry ne = e;
    int first = -1, count = 0;
    for (int c = 0; c < e.components; ++c) {
      int m = input_map[size_t(e.first + c)];
      if (m >= 0) {
        if (first < 0) first = m;
        ++count;
      }
    }
    if (count == 0) continue;
    // Components are kept contiguous only if all are read; otherwise record them one by one.
    if (count == e.components) {
      ne.first = first;
      out->inputs.push_back(ne);
    } else {
      for (int c = 0; c < e.components; ++c) {
        int m = input_map[size_t(e.first + c)];
        if (m < 0) continue;
        out->inputs.push_back(ShaderSignatureEntry{e.semantic, 1, m, c});
      }
    }
  }
  out->outputs = outputs;
  out->samplers = samplers_;
  out->sampler_elements = sampler_elements_;
  out->sampler_textures = sampler_textures_;
  out->texture_elements = texture_elements_;
  out->uniforms.clear();
  for (const UniformRead& u : uniform_reads_) {
    int m = input_map[size_t(u.input)];
    if (m >= 0) out->uniforms.push_back(UniformRead{u.var, u.component, m});
  }
  std::string err = out->program.verify();
  if (!err.empty()) {
    error("E5002", entry->loc, "internal error: generated program is invalid: " + err);
    return false;
  }
  return true;
}

}  // namespace

bool lower_shader(const Ast& ast, const FunctionDecl* entry, const LowerOptions& opts,
                  LoweredShader* out, Diagnostics& diags) {
  if (!entry || !entry->body) return false;
  Lowerer l(ast, opts, diags);
  return l.run(entry, out);
}

bool eval_constant(const Ast& ast, const Expr* e, const Type& type, std::vector<float>* out,
                   const std::function<bool(const VarDecl*, std::vector<float>*)>& globals,
                   Diagnostics& diags) {
  LowerOptions o;
  o.uniform_value = globals;
  Lowerer l(ast, o, diags);
  Value v = l.init_value(e, type);
  out->clear();
  for (VReg r : v) {
    float f;
    if (!l.b.is_constant(r, &f)) return false;
    out->push_back(f);
  }
  return !l.failed;
}
