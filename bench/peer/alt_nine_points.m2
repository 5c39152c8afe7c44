-- Alt's nine-point problem for Macaulay2's MonodromySolver, in the formulation synth solves
-- (docs/formulations.md#four-bar-equations, Wampler, Morgan & Sommese 1992): unknowns x, xb, a, ab, y, yb, b, bb,
-- g_j = θ_j − 1, h_j = θ̄_j − 1 (j = 1..8); parameters d_j = δ_j and e_j = δ̄_j.
-- The seed pair is the explicit one of docs/formulations.md#four-bar-start-pair. Prints one line
--   solutions N, paths P, cpu seconds S, seed residual R
-- Run by bench/peer/alt.sh; the seed comes from the environment (SYNTH_PEER_SEED, default 1).
needsPackage "MonodromySolver"
seed = value(if getenv "SYNTH_PEER_SEED" == "" then "1" else getenv "SYNTH_PEER_SEED")
setRandomSeed seed

S = CC[d_1..d_8, e_1..e_8]
R = S[x, xb, a, ab, y, yb, b, bb, g_1..g_8, h_1..h_8]
altEquations = flatten for j from 1 to 8 list {
    g_j*x*(ab - e_j) + h_j*xb*(a - d_j) + d_j*(ab - xb) + e_j*(a - x) - d_j*e_j,
    g_j*y*(bb - e_j) + h_j*yb*(b - d_j) + d_j*(bb - yb) + e_j*(b - y) - d_j*e_j,
    g_j + h_j + g_j*h_j}

-- Seed pair: random dyads and rotations near the unit circle, then for each j the δ_j, δ̄_j
-- where both dyad equations hold (f − g is linear, f then quadratic in δ_j).
cnormal = () -> sqrt(-2*log(random RR))*exp(2*pi*ii*random RR)
(X, XB, A, AB, Y, YB, B, BB) = toSequence apply(8, i -> cnormal())
thetas = apply(8, j -> exp(ii*2*pi*random RR + 0.3*cnormal()))
deltas = {}; deltabars = {};
for j from 0 to 7 do (
    th := thetas#j; thb := 1/th; ga := th - 1; gb := thb - 1;
    c1 := AB - thb*XB; cb1 := A - th*X; c0 := ga*X*AB + gb*XB*A;
    k1 := BB - thb*YB; kb1 := B - th*Y; k0 := ga*Y*BB + gb*YB*B;
    alpha := -(c1 - k1)/(cb1 - kb1); beta := -(c0 - k0)/(cb1 - kb1);
    qa := -alpha; qb := c1 + cb1*alpha - beta; qc := cb1*beta + c0;
    dl := (-qb + sqrt(qb^2 - 4*qa*qc))/(2*qa);
    deltas = append(deltas, dl); deltabars = append(deltabars, alpha*dl + beta));
p0 = point {deltas | deltabars}
x0 = point {{X, XB, A, AB, Y, YB, B, BB} | apply(thetas, t -> t - 1) | apply(thetas, t -> 1/t - 1)}

PS = polySystem altEquations
specialized = specializeSystem(p0, PS)
seedResidual = max apply(specialized, f -> abs sub(f, matrix x0))
if seedResidual > 1e-8 then error("seed pair residual " | toString seedResidual)

cpu0 = cpuTime()
-- SYNTH_PEER_TARGET (for a quick check of this script) stops at that many solutions.
targetCount = if getenv "SYNTH_PEER_TARGET" == "" then null else value getenv "SYNTH_PEER_TARGET"
(V, npaths) = monodromySolve(PS, p0, {x0}, TargetSolutionCount => targetCount)
cpu = cpuTime() - cpu0
<< "solutions " << length V.PartialSols << ", paths " << npaths
   << ", cpu seconds " << cpu << ", seed residual " << seedResidual << endl
exit 0
