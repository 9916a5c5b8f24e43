{
  "_K": 0,
  "_cx": 23.5,
  "_cy": 19.5,
  "_frame": "camera",
  "_fx": 60.0,
  "_fy": 60.0,
  "_height": 40,
  "_skew": 0.0,
  "_width": 48
}
