//! Built-in functions f(x) >= 0 that a `tabulated` warp can turn into a pdf.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    Gaussian,
    QuarterCircle,
    Cos,
    Sin,
    SinSquared,
    Linear,
    Square,
    Exp,
    Step,
}

impl Function {
    pub const ALL: [Function; 9] = [
        Function::Gaussian,
        Function::QuarterCircle,
        Function::Cos,
        Function::Sin,
        Function::SinSquared,
        Function::Linear,
        Function::Square,
        Function::Exp,
        Function::Step,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Function::Gaussian => "gaussian",
            Function::QuarterCircle => "quarter-circle",
            Function::Cos => "cos",
            Function::Sin => "sin",
            Function::SinSquared => "sin2",
            Function::Linear => "x",
            Function::Square => "x2",
            Function::Exp => "exp",
            Function::Step => "step",
        }
    }

    pub fn formula(self) -> &'static str {
        match self {
            Function::Gaussian => "exp(-x^2)",
            Function::QuarterCircle => "sqrt(1 - x^2)",
            Function::Cos => "cos(x)",
            Function::Sin => "sin(x)",
            Function::SinSquared => "sin(x)^2",
            Function::Linear => "x",
            Function::Square => "x^2",
            Function::Exp => "exp(x)",
            Function::Step => "1 for x < 0.5, else 0.25",
        }
    }

    pub fn from_name(name: &str) -> Option<Function> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    pub fn eval(self, x: f64) -> f64 {
        match self {
            Function::Gaussian => (-x * x).exp(),
            Function::QuarterCircle => (1.0 - x * x).sqrt(),
            Function::Cos => x.cos(),
            Function::Sin => x.sin(),
            Function::SinSquared => x.sin().powi(2),
            Function::Linear => x,
            Function::Square => x * x,
            Function::Exp => x.exp(),
            Function::Step => {
                if x < 0.5 {
                    1.0
                } else {
                    0.25
                }
            }
        }
    }
}
