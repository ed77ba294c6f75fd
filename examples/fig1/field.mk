# field.mk - the field of the Fig. 1 study: a sum of five pieces chosen
# so that every part of the split is visible, on the torus (R = 1, r = 0.5)
# with a spherical cavity (centre (1,0,0), radius 0.25).  The field stage
# depends on this file: edit it and only the field and what follows are
# rebuilt.
#   (z y, x z, sin 2x)                     a generic field (curl and eta)
#   0.5 (-y, x, 0) / rho^2                 harmonic around the z axis (h_t)
#   0.1 (p - c) / |p - c|^3, c = (1,0,0)   harmonic, normal on the cavity (h_n)
#   0.4 grad(FT FC)                        a gradient vanishing on the boundary
#                                          (d_alpha): FT = 0.25 - (rho-1)^2 - z^2
#                                          is 0 on the torus, FC = |p - c|^2 -
#                                          0.0625 on the cavity
RH = sqrt(x^2+y^2)
Q = ((x-1)^2+y^2+z^2)^1.5
FT = (0.25-($(RH)-1)^2-z^2)
FC = ((x-1)^2+y^2+z^2-0.0625)
VX = z*y - 0.5*y/(x^2+y^2) + 0.1*(x-1)/$(Q) + 0.4*($(FC)*(-2*($(RH)-1)*x/$(RH)) + $(FT)*2*(x-1))
VY = x*z + 0.5*x/(x^2+y^2) + 0.1*y/$(Q) + 0.4*($(FC)*(-2*($(RH)-1)*y/$(RH)) + $(FT)*2*y)
VZ = sin(2*x) + 0.1*z/$(Q) + 0.4*($(FC)*(-2*z) + $(FT)*2*z)
