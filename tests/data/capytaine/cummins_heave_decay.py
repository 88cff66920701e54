"""An independent check of keel's Cummins heave decay of Capytaine's case A box (used by
tests/it/bem.rs): the heave impulse response from B33 of box_case_A.json by a cubic spline on a
fine uniform grid with a power-law tail and trapezoidal cosine transforms (not keel's exact
piecewise-linear transform), then (M + A_inf) z'' + int K z' + C z = 0 from z = 0.2 m at rest,
integrated with semi-implicit Euler at dt = 0.01 s. Run from the repository root:
    python3 tests/data/capytaine/cummins_heave_decay.py
Printed (numpy 2.x, scipy 1.17): half periods 2.456 2.286 2.196 2.209 2.19 2.189 2.177 2.182 s
and maxima at t = 4.72, 9.17, 13.56, 17.93, 22.29 s of 0.0854, 0.0268, 0.00908, 0.00318,
0.00115 m: a decay period of 4.38 s (maxima 2-5) where T_n/sqrt(1 - zeta^2) = 4.64 s.
"""
import json,math,numpy as np
from scipy.interpolate import CubicSpline
d=json.load(open('tests/data/capytaine/box_case_A.json'))
h=d['hydrodynamics']
w=np.array(h['omega_rad_s']); B=np.array([x[2][2] for x in h['radiation_damping']])
Ainf=h['added_mass_infinite_frequency'][2][2]
M=461250.; C=2262431.25
# B on fine grid: spline, B(0)=0, tail ~ (wN/w)^p beyond wN
ww=np.concatenate([[0],w]); BB=np.concatenate([[0],B])
cs=CubicSpline(ww,BB)
p=-math.log(B[-1]/B[-3])/math.log(w[-1]/w[-3]); print('tail p',p)
wf=np.arange(0,200,0.002)
Bf=np.where(wf<=w[-1], cs(np.minimum(wf,w[-1])), B[-1]*(w[-1]/np.maximum(wf,1e-9))**p)
dt=0.01; T=60; t=np.arange(0,T+dt/2,dt)
K=np.array([2/math.pi*np.trapezoid(Bf*np.cos(wf*ti),wf) for ti in t])
# Ogilvie check at w_n
for om in [1.0,1.37,2.0]:
    A=Ainf-np.trapezoid(K*np.sin(om*t),t)/om; Bc=np.trapezoid(K*np.cos(om*t),t)
    print(om, A, Bc)
# integrate: (M+Ainf) a + conv + C z = 0, semi-implicit Euler
n=4000; z=np.zeros(n); v=np.zeros(n); z[0]=0.2
m=M+Ainf
for k in range(n-1):
    L=min(k+1,len(K))
    conv=dt*(np.dot(K[:L], v[k::-1][:L]) - 0.5*K[0]*v[k]) if k>0 else 0.5*dt*K[0]*v[0]
    a=(-C*z[k]-conv)/m
    v[k+1]=v[k]+dt*a; z[k+1]=z[k]+dt*v[k+1]
tt=np.arange(n)*dt
zc=[tt[i-1]+dt*(-z[i-1])/(z[i]-z[i-1]) for i in range(1,n) if z[i-1]*z[i]<0]
print('half periods',np.round(np.diff(zc)[:8],3))
mx=[(round(tt[i],2),z[i]) for i in range(1,n-1) if z[i]>z[i-1] and z[i]>z[i+1]]
print(mx[:5])
