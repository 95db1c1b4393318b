"""A check of the Markov model's first-order cell chain against a second-order one (the state
a pair of cells, where a particle was a lag ago and where it is), on a run's recorded track
(markov_track.bin). Not shipped as a model: it tells whether the order of the chain, rather
than the lumping into cells, makes a short-lag fit mix too fast (docs/markov.md, the lag).

Lacey's index on the same cells for the DEM and for the chain (predicted expected volumes,
sigma_r^2 = p(1 - p)/n_bar added back, the simple rule); mixing time where it reaches 0.8;
error (t_pred - t0)/(t_dem - t0) - 1 with t0 the window's start.

Usage: python3 compare/markov/second_order.py TRACK FROM TO CELL_M LAG_SAMPLES ORDER
  e.g. for compare/markov/second_order.txt (the drum's third window, 0.08 s lag):
  for o in 1 2; do python3 compare/markov/second_order.py \\
      /tmp/mixdem_markov_runs/drum_long/markov_track.bin 0.5 1.31 0.018 4 $o; done
Needs numpy.
"""
import numpy as np, json, struct, sys
def read(path):
    b = open(path,'rb').read()
    assert b[:12]==b'MIXDEMTRACK1'
    L = struct.unpack_from('<Q',b,12)[0]; at=20+L
    info=json.loads(b[20:at]); n=struct.unpack_from('<Q',b,at)[0]; at+=8
    vol=np.frombuffer(b,'<f8',n,at); at+=8*n
    tr=np.frombuffer(b,'u1',n,at).astype(bool); at+=n
    rec=64+12*n; m=(len(b)-at)//rec
    T=[];X=np.empty((m,n,3),np.float32)
    for k in range(m):
        o=at+k*rec; T.append(struct.unpack_from('<d',b,o)[0])
        X[k]=np.frombuffer(b,'<f4',3*n,o+64).reshape(n,3)
    return info,vol,tr,np.array(T),X
path, t0, t1, cell, lagk = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
order = int(sys.argv[6]) if len(sys.argv)>6 else 1
info,vol,tr,T,X=read(path)
n=len(vol); dt=T[1]-T[0]
lo=np.nanmin(X.reshape(-1,3),0); d=(np.nanmax(X.reshape(-1,3),0)-lo)//cell+1; d=d.astype(np.int64)
C=np.floor((X-lo)/cell).astype(np.int64); C=np.clip(C,0,d-1)
key=C[...,0]+d[0]*(C[...,1]+d[1]*C[...,2])  # (m,n)
k0=int(round((t0-T[0])/dt)); k1=int(round((t1-T[0])/dt))
cells,inv=np.unique(key,return_inverse=True); inv=inv.reshape(key.shape); nc=len(cells)
p=np.average(tr,weights=vol)
def lacey_from(A,B):
    tot=A+B; occ=tot>0
    x=np.where(occ,A/np.where(occ,tot,1),0)
    w=tot/tot.sum(); s2=np.sum(w*(x-p)**2)
    nbar=(np.sum(occ*1.0)); nbar = n/ max(nbar,1)
    s0=p*(1-p); sr=s0/nbar
    return s2,s0,sr
def lacey_dem(k):
    A=np.bincount(inv[k],weights=vol*tr,minlength=nc); B=np.bincount(inv[k],weights=vol*(~tr),minlength=nc)
    s2,s0,sr=lacey_from(A,B); return (s0-s2)/(s0-sr)
# states
if order==1:
    def state(k): return inv[k]
else:
    def state(k): return inv[k-lagk]*nc+inv[k]
kstart=k0+(lagk if order==2 else 0)
pairs=[]
for k in range(kstart,k1-lagk+1):
    pairs.append((state(k),state(k+lagk)))
a=np.concatenate([q[0] for q in pairs]); bb=np.concatenate([q[1] for q in pairs]); w=np.tile(vol,len(pairs))
st,ia=np.unique(np.concatenate([a,bb]),return_inverse=True); ns=len(st)
ia_a=ia[:len(a)]; ia_b=ia[len(a):]
# sparse P
flat=ia_a.astype(np.int64)*ns+ia_b
u,cnt=np.unique(flat,return_counts=True)
wt=np.bincount(np.searchsorted(u,flat),weights=w)
rows=u//ns; cols=u%ns
rowsum=np.bincount(rows,weights=wt,minlength=ns)
pv=wt/rowsum[rows]
def step(s):
    out=np.bincount(cols,weights=s[rows]*pv,minlength=ns)
    lost=s*(rowsum==0); out+=lost  # states never left: stay
    return out
# initial: DEM at kstart
s_st=state(kstart); idx=np.searchsorted(st,s_st); ok=(idx<ns)&(st[np.minimum(idx,ns-1)]==s_st)
sA=np.zeros(ns); sB=np.zeros(ns)
np.add.at(sA,idx[ok],(vol*tr)[ok]); np.add.at(sB,idx[ok],(vol*(~tr))[ok])
cur_cell = (st % nc) if order==2 else st
tt=T[kstart]; out=[]
m=len(T)
kk=kstart
while kk < m:
    A=np.bincount(cur_cell,weights=sA,minlength=nc); B=np.bincount(cur_cell,weights=sB,minlength=nc)
    s2,s0,sr=lacey_from(A,B); Mp=(s0-(s2+sr))/(s0-sr)
    out.append((T[kk],Mp,lacey_dem(kk)))
    sA=step(sA); sB=step(sB); kk+=lagk
def cross(rows,j):
    for i in range(1,len(rows)):
        if rows[i-1][j]<0.8<=rows[i][j]:
            a,b=rows[i-1],rows[i]; return a[0]+(0.8-a[j])/(b[j]-a[j])*(b[0]-a[0])
# dem at every sample
dem=[(T[k],0,lacey_dem(k)) for k in range(kstart,m)]
tp=cross(out,1); td=cross(dem,2)
rms=np.sqrt(np.mean([(r[1]-r[2])**2 for r in out]))
ref=T[k0]
print(f"order {order} lag {lagk*dt:.2f} cells {nc} states {ns} t_pred {tp} t_dem {td} err {(tp-ref)/(td-ref)-1 if tp and td else None} rms {rms:.3f}")
