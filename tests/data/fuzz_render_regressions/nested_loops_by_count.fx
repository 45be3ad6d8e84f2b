// Three nested 4096-iteration loops: each loop is within the per-loop limit, together they
// are 6.9e10 loop bodies (a hang without the script's command budget, kMaxCommands).
float Many = 4096;
float4 Black = {0, 0, 0, 1};
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 PS() : COLOR { return 1; }
technique T < string Script = "ClearSetColor=Black; LoopByCount=Many; LoopByCount=Many; LoopByCount=Many; Clear=Color; LoopEnd=; LoopEnd=; LoopEnd=; Pass=P;"; > {
  pass P < string Script = "Draw=Buffer;"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
}
