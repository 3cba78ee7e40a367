//! The CPU levels the spring loops are compiled for, and which of them this CPU has.

use bevy::prelude::Reflect;

/// Which CPU level the spring loops (and the passes over the bodies beside them) are compiled
/// for. The default is the widest this CPU has ([`SpringKernel::fastest`]).
#[derive(Reflect, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpringKernel {
    /// The baseline target (SSE2 on x86-64): the reference every other level is tested against.
    Portable,
    /// The same source compiled for AVX2: four springs to a register.
    Avx2,
    /// The same source compiled for AVX-512 (F, VL): eight springs to a register.
    Avx512,
}

impl SpringKernel {
    pub const ALL: [SpringKernel; 3] = [SpringKernel::Portable, SpringKernel::Avx2, SpringKernel::Avx512];

    /// The name used on the command line and in `swish bench`.
    pub fn name(self) -> &'static str {
        match self {
            SpringKernel::Portable => "portable",
            SpringKernel::Avx2 => "avx2",
            SpringKernel::Avx512 => "avx512",
        }
    }

    /// Whether this CPU can run the level.
    pub fn is_available(self) -> bool {
        match self {
            SpringKernel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            SpringKernel::Avx512 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Every level this CPU can run, the portable one first.
    pub fn available() -> Vec<SpringKernel> {
        SpringKernel::ALL.into_iter().filter(|k| k.is_available()).collect()
    }

    /// The widest level this CPU has: AVX-512, else AVX2, else the portable one.
    pub fn fastest() -> SpringKernel {
        static FASTEST: std::sync::OnceLock<SpringKernel> = std::sync::OnceLock::new();
        *FASTEST.get_or_init(|| *SpringKernel::available().last().expect("the portable level"))
    }

    /// This level where the CPU can run it, else the portable one (the same result).
    pub fn usable(self) -> SpringKernel {
        if self.is_available() {
            self
        } else {
            SpringKernel::Portable
        }
    }

    /// Runs `pass` compiled for this level where the CPU can run it, else as the baseline target
    /// compiles it: for the spring loops and the passes over the bodies beside them (RK4's stage
    /// updates, gravity and drag, the state check), the same bits either way.
    /// `pass` should be an `#[inline(always)]` closure; whatever it leaves a call of its own is
    /// compiled for the baseline (slower, never wrong).
    #[inline(always)]
    pub fn in_its_lanes<R>(self, pass: impl FnOnce() -> R) -> R {
        #[cfg(target_arch = "x86_64")]
        match self.usable() {
            SpringKernel::Portable => {}
            SpringKernel::Avx2 => {
                /// # Safety
                /// The CPU must have AVX2.
                #[target_feature(enable = "avx,avx2")]
                unsafe fn avx2<R>(pass: impl FnOnce() -> R) -> R {
                    pass()
                }
                // SAFETY: `usable` checked that this CPU has the level's features.
                return unsafe { avx2(pass) };
            }
            SpringKernel::Avx512 => {
                /// # Safety
                /// The CPU must have AVX-512 F and VL.
                #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
                unsafe fn avx512<R>(pass: impl FnOnce() -> R) -> R {
                    pass()
                }
                // SAFETY: as above.
                return unsafe { avx512(pass) };
            }
        }
        pass()
    }
}

/// The widest level this CPU has.
impl Default for SpringKernel {
    fn default() -> Self {
        SpringKernel::fastest()
    }
}

impl std::fmt::Display for SpringKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Serialized by its name.
impl serde::Serialize for SpringKernel {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl std::str::FromStr for SpringKernel {
    type Err = String;

    /// A level by name; one this CPU cannot run is an error that says so.
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        let names: Vec<_> = SpringKernel::ALL.iter().map(|k| k.name()).collect();
        let kernel = SpringKernel::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| format!("unknown spring kernel `{name}` (expected one of: {})", names.join(", ")))?;
        if !kernel.is_available() {
            let available: Vec<_> = SpringKernel::available().iter().map(|k| k.name()).collect();
            return Err(format!(
                "this CPU cannot run the `{name}` spring kernel (it can run: {})",
                available.join(", ")
            ));
        }
        Ok(kernel)
    }
}
