//! Proofs that this CPU has an instruction set: zero-sized values that only run-time detection
//! makes, so that holding one is the check. Every register type of [`super`] is built from one
//! of these, and every kernel entered with one ([`token_function`]); this file alone names each
//! set's features, in its detection and in the attribute that compiles a kernel for it.

/// Proof that this CPU has AVX-512 F, AVX2 and FMA (the kernels for AVX-512 use AVX2 and FMA
/// instructions too, and conversions between 256- and 512-bit registers).
#[derive(Clone, Copy, Debug)]
pub struct Avx512Token {
    _detected: (),
}

/// Proof that this CPU has AVX2 and FMA.
#[derive(Clone, Copy, Debug)]
pub struct Avx2Token {
    _detected: (),
}

impl Avx512Token {
    /// The token, where this CPU (and its operating system, which must save the registers) has
    /// every feature the token stands for.
    pub fn detect() -> Option<Self> {
        let detected = is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma");
        detected.then_some(Self { _detected: () })
    }

    /// The token of a register type that exists, which was built from one (see
    /// [`super::Lanes::token`]).
    ///
    /// # Safety
    /// This CPU has the features of [`Avx512Token::detect`].
    #[inline(always)]
    pub(super) unsafe fn already_detected() -> Self {
        Self { _detected: () }
    }

    /// AVX2 and FMA, which this token's detection checked too.
    pub fn avx2(self) -> Avx2Token {
        Avx2Token { _detected: () }
    }
}

impl Avx2Token {
    /// The token, where this CPU (and its operating system) has AVX2 and FMA.
    pub fn detect() -> Option<Self> {
        let detected = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
        detected.then_some(Self { _detected: () })
    }

    /// See [`Avx512Token::already_detected`].
    ///
    /// # Safety
    /// This CPU has AVX2 and FMA.
    #[inline(always)]
    pub(super) unsafe fn already_detected() -> Self {
        Self { _detected: () }
    }
}

/// Defines the safe function `fn $name(token: Avx512Token or Avx2Token, ...)` whose body is
/// compiled with the features the token proves: the way a kernel is entered, so that holding
/// the token is the check. The feature lists here are those the tokens' `detect` checks.
macro_rules! token_function {
    (
        $(#[$attribute:meta])*
        fn $name:ident($token:ident: Avx512Token $(, $argument:ident: $type:ty)* $(,)?)
            -> $output:ty $body:block
    ) => {
        $crate::lanes::token_function! {
            @"avx512f,avx2,fma" $(#[$attribute])*
            fn $name($token: $crate::lanes::Avx512Token $(, $argument: $type)*) -> $output $body
        }
    };
    (
        $(#[$attribute:meta])*
        fn $name:ident($token:ident: Avx2Token $(, $argument:ident: $type:ty)* $(,)?)
            -> $output:ty $body:block
    ) => {
        $crate::lanes::token_function! {
            @"avx2,fma" $(#[$attribute])*
            fn $name($token: $crate::lanes::Avx2Token $(, $argument: $type)*) -> $output $body
        }
    };
    (
        @$features:literal $(#[$attribute:meta])*
        fn $name:ident($token:ident: $token_type:ty $(, $argument:ident: $type:ty)*)
            -> $output:ty $body:block
    ) => {
        $(#[$attribute])*
        fn $name($token: $token_type $(, $argument: $type)*) -> $output {
            #[target_feature(enable = $features)]
            fn compiled($token: $token_type $(, $argument: $type)*) -> $output $body
            // SAFETY: `compiled` needs exactly the features whose detection made `$token`.
            unsafe { compiled($token $(, $argument)*) }
        }
    };
}
pub(crate) use token_function;

/// The instruction set a kernel runs on, with its proof: detected once where a batch's buffers
/// are made, then passed to every block of it.
#[derive(Clone, Copy, Debug)]
pub enum InstructionSet {
    Avx512(Avx512Token),
    Avx2(Avx2Token),
}

impl InstructionSet {
    /// Every set the program has kernels for, fastest first, each with its name and, where this
    /// CPU has it, its proof.
    pub fn all() -> [(&'static str, Option<Self>); 2] {
        let avx512 = Avx512Token::detect();
        let avx2 = avx512.map(Avx512Token::avx2).or_else(Avx2Token::detect);
        [
            ("AVX-512", avx512.map(Self::Avx512)),
            ("AVX2+FMA", avx2.map(Self::Avx2)),
        ]
    }

    /// The fastest set this CPU has; `None` where it has none (the scalar path).
    pub fn detect() -> Option<Self> {
        Self::available().next()
    }

    /// The sets this CPU has, fastest first: the kernels the tests check against each other.
    pub fn available() -> impl Iterator<Item = Self> {
        Self::all().into_iter().filter_map(|(_, set)| set)
    }
}
