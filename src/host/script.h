// DXSAS 0.8 scripts (d3d9-reference.md §6.3; SDK04 "Standard Annotation Scripting Syntax", as
// NVIDIA FX Composer's effects use them): string annotations `Script` holding
// `Command=Argument;...` that say what a technique and its passes draw, and where.
//
// Where scripts are:
//   * the global `float Script : STANDARDSGLOBAL < string Script = "Technique=Main;"; >`
//     chooses the technique when the host names none. "Technique=P?A:B:C" offers a choice:
//     the integer value of parameter P picks A, B, C (clamped), the first without such a
//     parameter;
//   * a technique's `Script` runs instead of "its passes in order";
//   * a pass's `Script` runs when the technique reaches the pass (after its states are set);
//     without one a pass is "Draw=Geometry".
// Commands (names in any letter case; the argument as written):
//   Technique=name            global script only (see above)
//   Pass=name                 technique script: set the pass's states, run its script
//   RenderColorTarget[0]=tex  draw into the RENDERCOLORTARGET texture `tex`; empty: back to
//                             the host's target (render_targets.h). RenderColorTarget1..3
//                             (multiple render targets) only with an empty argument (E9006)
//   RenderDepthStencilTarget=tex   likewise the depth buffer; empty: the host's
//   ClearSetColor=p, ClearSetDepth=p, ClearSetStencil=p   the values Clear uses, from
//                             parameters (a float4; a float3 has alpha 1); defaults: the
//                             host's clear colour and depth, stencil 0
//   Clear=Color|Depth|Stencil clears the current target or depth buffer (all of it); Color0
//                             is Color, Depth0 Depth, Stencil0 Stencil
//   Draw=Geometry|Scene       draws the host's meshes with the current pass
//   Draw=Buffer               draws a full-screen quad (clip-space -1..1, z = 0, uv (0, 0) at
//                             the top left) with the current pass. Pixel centres are D3D9's,
//                             so uv at a pixel centre is x / width: the effects add half a
//                             texel themselves (Quad.fxh's QuadTexelOffsets = 0.5 /
//                             VIEWPORTPIXELSIZE), as they did in FX Composer
//   ScriptExternal=[color]    the host draws its scene here: the host's meshes with a plain
//                             lit material of fxr's own (a post-processing effect's input)
//   LoopByCount=p ... LoopEnd=   repeat the commands between them int(p) times (at most
//                             4096; a script runs at most 2^20 commands in all, E6041);
//                             LoopGetIndex=p / LoopGetCount=p store the index / count in
//                             parameter p
//   ScriptSignature=color     declares the script's output: accepted, nothing to do
//   Hint, RenderPort, GeometryList: ignored with warning W6040 (FX Composer's scene and
//                             viewport hints; nothing to do for a single-viewport host)
//   LoopByType (loops over the host's lights or objects): E6041, not supported
// VIEWPORTPIXELSIZE stays the host's viewport size during a script, also while drawing into a
// smaller target: the NVIDIA effects compute a down-sampled target's texel size from the
// window's (post_bloom: DOWNSAMPLE_SCALE / WindowSize), as FX Composer bound it.
// Errors (at the Script annotation, naming the command): E6041 an unknown command or a
// command where it cannot be (Draw in a technique script, Pass in a pass script), a missing
// LoopEnd; E6042 a name that is no render target, pass, technique or parameter of the effect,
// or a Clear/Draw argument it does not know. After the script the targets are the host's
// again.
#pragma once

#include <string>
#include <vector>

#include "fx/effect.h"

namespace fxr::host {

struct ScriptCommand {
  std::string name;  // as written
  std::string argument;
};

// Splits "A=b; C=d;" into commands (whitespace around names and arguments dropped, empty
// commands skipped). False with `error` set for a command without '='.
bool parse_script(const std::string& text, std::vector<ScriptCommand>* out, std::string* error);

// Whether drawing the technique runs a script: it or one of its passes has a Script annotation.
bool technique_is_scripted(const fx::TechniqueModel& technique);

// The technique the STANDARDSGLOBAL script names ("" when there is none). E6042/E6041 in
// `diags` when it names no technique of the effect or cannot be read.
std::string script_technique(const fx::Effect& effect, fx::Diagnostics& diags);

}  // namespace fxr::host
