# LLE (Roweis and Saul 2000): spectrum of (I - W)^T (I - W), W the 1-ring (or kNN) reconstruction weights.
defaults:
  - operator_params: default   # descriptor.operator_params.reg=1e-3, ...
  - _self_
name: lle
operator: lle                   # any registered operator: cotangent | graph | lle | robust
params:
  n_eigs: 33
  normalize: true   # log(m_i) - log(m_1), as LESI
