// A 16384 x 16384 float target (4 GiB: beyond the 1 GiB budget of an effect's targets) and a
// MipLevels that does not fit an int (int() of it was undefined behaviour).
texture Big : RENDERCOLORTARGET < float2 Dimensions = {16384, 16384}; string Format = "A32B32G32R32F"; >;
texture Small : RENDERCOLORTARGET < float2 Dimensions = {4, 4}; float MipLevels = 1e30; >;
float4 VS(float3 p : POSITION) : POSITION { return float4(p, 1); }
float4 PS() : COLOR { return 1; }
technique T < string Script = "RenderColorTarget0=Small; Pass=P;"; > {
  pass P < string Script = "Draw=Buffer;"; > { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); }
}
