{
  "_K": 0,
  "_cx": 319.5,
  "_cy": 239.5,
  "_frame": "camera",
  "_fx": 525.0,
  "_fy": 525.0,
  "_height": 480,
  "_skew": 0.0,
  "_width": 640
}
