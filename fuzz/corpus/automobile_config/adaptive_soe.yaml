simulation: {formulation: continuous, adaptive: true, history: soe, rtol: 1.0e-4, atol: 1.0e-7}
