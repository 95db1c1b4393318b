import re, sys, collections
G = [
 ("barriers / waiting", r"engine::team::Barrier|sched_yield|yield_now|futex"),
 ("grain pair loop", r"chunked::eval_close|chunked::gather_chunk|chunked::cross_chunk|PairLaw|mixdem::contact::|chunked::ended"),
 ("wall / mesh path", r"dynamics::interact::wall_contact|dynamics::interact::evaluate_wall|WallPass|mesh_contact|closest_point|triangle|mixdem::geometry::|engine::near::|NearWalls|engine::walls::|engine::moving::|kernel::triangles"),
 ("neighbour rebuild", r"engine::neighbours::|NeighbourList|engine::rebuild|engine::refresh|kernel::cells|BroadPhase|parry3d|rapier3d|RapierSearch|chunked::Layout|assign_cross_slots|chunk_bounds"),
 ("integrator", r"mixdem::dynamics::|clumps|VelocityVerlet"),
 ("outputs / observers", r"mixdem::output::|mixdem::run::observe|observe_plots|mixdem::measure::|mixdem::export::|BackgroundWriter|png::|csv::|vtk|summary_row|write_run_json"),
 ("setup (scenario build)", r"mixdem::scenario::"),
]
C=[(g,re.compile(r)) for g,r in G]
IDLE=re.compile(r"rayon_core::sleep|WorkerThread::wait_until|rayon_core::latch|crossbeam")
WORK=re.compile(r"mixdem::|parry3d|rapier3d|rayon::iter")
stacks=[]; fr=[]
for line in open(sys.argv[1]):
    if line.startswith("\t"):
        p=line.split(None,1); fr.append(p[1].strip() if len(p)>1 else "?")
    else:
        if fr: stacks.append(fr)
        fr=[]
if fr: stacks.append(fr)
def group(fs):
    # idle rayon worker: a wait/sleep frame reached before any work frame
    for f in fs:
        if WORK.search(f): break
        if IDLE.search(f): return "barriers / waiting"
    for f in fs:
        for g,rx in C:
            if rx.search(f): return g
    return None
res=[group(fs) for fs in stacks]
# stolen rayon jobs carry no caller frames: charge them by the group that the same
# (leaf, next frame) pair has where the full stack is seen
seen=collections.defaultdict(collections.Counter)
for fs,g in zip(stacks,res):
    if g: seen[tuple(fs[:2])][g]+=1
cnt=collections.Counter(); leaf=collections.Counter(); orph=0
for fs,g in zip(stacks,res):
    if g is None:
        k=tuple(fs[:2])
        if seen.get(k): g=seen[k].most_common(1)[0][0]; orph+=1
        elif any("team_step" in f for f in fs): g="other: team-step body"
        else: g="other"
    cnt[g]+=1; leaf[(g,fs[0])]+=1
n=len(stacks)
print(f"Grouped breakdown: {n} cpu-clock samples (all threads). Each sample goes to the first")
print("group matched walking its stack from the leaf up, so a generic leaf (closure, memmove,")
print("malloc) is charged to the engine phase that called it; an idle rayon worker counts as")
print(f"waiting; {100*orph/n:.1f} % of samples are stolen rayon jobs without caller frames, charged")
print("by the group their (leaf, next frame) pair has in fully unwound samples.")
for g in [x for x,_ in G]+["other: team-step body","other"]:
    print(f"  {g:28s} {100*cnt[g]/n:6.1f} %")
print("\nLargest (group, leaf symbol) pairs:")
for (g,f),c in leaf.most_common(10):
    print(f"  {100*c/n:5.1f}%  {g:24s} {f[:95]}")
print("\nInclusive share (percent of samples whose unwound stack holds the frame; stolen")
print("rayon jobs without caller frames are not counted here):")
for name,rx in [("engine::rebuild (list rebuild)",r"mixdem::backend::engine::rebuild"),
                ("RapierSearch::grain_pairs",r"RapierSearch as mixdem::backend::engine::Search>::grain_pairs"),
                ("BroadPhaseBvh::update",r"BroadPhaseBvh>::update"),
                ("NearWalls::rebuild",r"NearWalls>::rebuild|near::NearWalls::rebuild"),
                ("team_step segment (stepping)",r"team_step::.*segment"),
                ("WallPass (grain-wall contacts)",r"WallPass"),
                ("Barrier::pool",r"team::Barrier::pool"),
                ("output:: / observe",r"mixdem::output::|mixdem::run::observe")]:
    r=re.compile(rx); k=sum(1 for fs in stacks if any(r.search(f) for f in fs))
    print(f"  {name:34s} {100*k/n:6.1f} %")
tids=collections.Counter()
for line in open(sys.argv[1]):
    if line and not line.startswith("\t") and line.strip():
        p=line.split(); tids[p[1] if len(p)>1 else "?"]+=1
print("\nSamples per thread:", ", ".join(f"tid {t}: {100*c/n:.1f} %" for t,c in tids.most_common(4)))
