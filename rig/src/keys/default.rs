//! Shorthands for defaults in the tables of keys.

use super::DefaultValue;

pub(crate) const fn number(x: f64) -> Option<DefaultValue> {
    Some(DefaultValue::Number(x))
}
pub(crate) const fn integer(i: i64) -> Option<DefaultValue> {
    Some(DefaultValue::Integer(i))
}
pub(crate) const fn boolean(b: bool) -> Option<DefaultValue> {
    Some(DefaultValue::Bool(b))
}
pub(crate) const fn color(c: [f32; 3]) -> Option<DefaultValue> {
    Some(DefaultValue::Color(c))
}
pub(crate) const fn vec2(v: [f32; 2]) -> Option<DefaultValue> {
    Some(DefaultValue::Vec2(v))
}
pub(crate) const fn vec3(v: [f32; 3]) -> Option<DefaultValue> {
    Some(DefaultValue::Vec3(v))
}
pub(crate) const fn word(w: &'static str) -> Option<DefaultValue> {
    Some(DefaultValue::Word(w))
}
pub(crate) const fn text(s: &'static str) -> Option<DefaultValue> {
    Some(DefaultValue::Text(s))
}
pub(crate) const fn names(n: &'static [&'static str]) -> Option<DefaultValue> {
    Some(DefaultValue::Names(n))
}
