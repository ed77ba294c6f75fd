# fields.mk - the analytic fields of the convergence study, as expressions
# of hodge-field(1).  Each field V is the sum of four parts known in closed
# form; the exact parts are sampled one column each (EXACT_*), in the order
# of the part names NAMES_<shape>_k<k>.  Every stage that samples a field
# depends on this file: edit it and only the fields and what follows them
# are rebuilt.
#
# For a shape with a function F that vanishes on the whole boundary:
#   grad  = grad((1+x) F)            exact: a gradient, potential 0 on the boundary
#   curl  = grad F x (1,0,1)          = curl(F (1,0,1)): divergence-free,
#                                       tangent to the boundary, its vector
#                                       potential zero on the boundary
#   harm  = the harmonic field of the shape (below)
#   eta   = grad(x y + z) = (y, x, 1)  grad of a harmonic function with no
#                                       flux through any boundary component
# As a 1-form, grad is d_alpha and curl is delta_beta; as a 2-form it is the
# other way round (a 2-form's d alpha is a curl, its delta beta a gradient).

# Solid torus about the z axis, R = 1, r = 0.4 (torus.geo):
#   F = 0.16 - (rho - 1)^2 - z^2, rho = sqrt(x^2+y^2);
#   harm = (-y, x, 0) / rho^2, tangent to the boundary, curl- and
#   divergence-free: the tangential harmonic 1-form (h_t) and the normal
#   harmonic 2-form (h_n).
T_RHO = sqrt(x^2+y^2)
T_F = (0.16-($(T_RHO)-1)^2-z^2)
T_FX = (-2*($(T_RHO)-1)*x/$(T_RHO))
T_FY = (-2*($(T_RHO)-1)*y/$(T_RHO))
T_FZ = (-2*z)
T_HX = (-y/(x^2+y^2))
T_HY = (x/(x^2+y^2))
T_HZ = 0

# Spherical shell 0.5 < |p| < 1 (shell.geo):
#   F = (|p|^2 - 0.25) (1 - |p|^2), grad F = 2 p (1.25 - 2 |p|^2);
#   harm = p / |p|^3 = grad(-1/|p|), normal to both spheres: the normal
#   harmonic 1-form (h_n) and the tangential harmonic 2-form (h_t).
S_P2 = (x^2+y^2+z^2)
S_F = (($(S_P2)-0.25)*(1-$(S_P2)))
S_FX = (2*x*(1.25-2*$(S_P2)))
S_FY = (2*y*(1.25-2*$(S_P2)))
S_FZ = (2*z*(1.25-2*$(S_P2)))
S_HX = (x/$(S_P2)^1.5)
S_HY = (y/$(S_P2)^1.5)
S_HZ = (z/$(S_P2)^1.5)

# the four parts of a shape s (T or S), as 12 quoted expressions
parts = '(1+x)*$($1_FX)+$($1_F)' '(1+x)*$($1_FY)' '(1+x)*$($1_FZ)' \
	'$($1_FY)' '$($1_FZ)-$($1_FX)' '-$($1_FY)' \
	'$($1_HX)' '$($1_HY)' '$($1_HZ)' \
	'y' 'x' '1'
# their sum, as 3 quoted expressions
sum = '(1+x)*$($1_FX)+$($1_F) + $($1_FY) + $($1_HX) + y' \
	'(1+x)*$($1_FY) + $($1_FZ)-$($1_FX) + $($1_HY) + x' \
	'(1+x)*$($1_FZ) - $($1_FY) + $($1_HZ) + 1'

EXACT_torus = $(call parts,T)
V_torus = $(call sum,T)
NAMES_torus_k1 = d_alpha,delta_beta,h_t,eta
NAMES_torus_k2 = delta_beta,d_alpha,h_n,eta

EXACT_shell = $(call parts,S)
V_shell = $(call sum,S)
NAMES_shell_k1 = d_alpha,delta_beta,h_n,eta
NAMES_shell_k2 = delta_beta,d_alpha,h_t,eta
